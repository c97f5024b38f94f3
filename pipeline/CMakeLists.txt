fivebar_library(pipeline SOURCES pipeline.cpp problems.cpp batch.cpp robust.cpp PUBLIC fivebar::report fivebar::optimize Threads::Threads)
target_compile_definitions(fivebar_pipeline PRIVATE FIVEBAR_VERSION="${PROJECT_VERSION}")
