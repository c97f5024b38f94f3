# The MuJoCo engine (docs/mujoco.md) only with FIVEBAR_WITH_MUJOCO; without it make_mujoco_engine()
# refuses with a message (mujoco_absent.cpp). MuJoCo's headers stay in the .cpp (an imported
# target's includes are SYSTEM: their warnings are not ours under -Werror).
if(FIVEBAR_WITH_MUJOCO)
  set(fivebar_sim_engine mujoco_engine.cpp)
else()
  set(fivebar_sim_engine mujoco_absent.cpp)
endif()
fivebar_library(sim SOURCES plant.cpp reference.cpp simulate.cpp trials.cpp mujoco_model.cpp ${fivebar_sim_engine}
                PUBLIC fivebar::control fivebar::trajectory Threads::Threads)
if(FIVEBAR_WITH_MUJOCO)
  target_link_libraries(fivebar_sim PRIVATE mujoco::mujoco)
  target_compile_definitions(fivebar_sim PUBLIC FIVEBAR_HAVE_MUJOCO)
endif()
