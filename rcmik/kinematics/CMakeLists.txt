target_sources(rcmik PRIVATE model.cc data.cc se3.cc manipulability.cc rcm.cc)
