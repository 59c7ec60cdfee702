target_sources(rcmik PRIVATE settings.cc number.cc path.cc scenario.cc ik_problem.cc stack.cc
                             joint_sampler.cc)
