#The paper 's identification of the micro-parameters (§3.3), run on the library' s own model.
tomodem_module(calibrate SOURCES hentz.cpp measure.cpp elastic.cpp strength.cpp compaction.cpp friction.cpp DEPS
                   tomodem::dem tomodem::curves Boost::headers fmt::fmt)
