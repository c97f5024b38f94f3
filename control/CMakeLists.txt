fivebar_library(control SOURCES ctc.cpp PUBLIC fivebar::model)
