fivebar_library(control SOURCES ctc.cpp monitor.cpp PUBLIC fivebar::model)
