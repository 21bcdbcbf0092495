tudp_add_library(tudp_sim
  SOURCES
    error.cpp files.cpp progress.cpp worker_pool.cpp rng.cpp shape.cpp mesh_io.cpp robot_model.cpp kinematics.cpp ik.cpp
    bullet_util.cpp bullet_multibody.cpp world_robot.cpp world.cpp world_state.cpp bench_physics.cpp egl_context.cpp
    camera.cpp tessellate.cpp renderer.cpp renderer_gl.cpp demo_scene.cpp bench_render.cpp
    action.cpp collision.cpp trajectory.cpp planner.cpp executor.cpp bench_motion.cpp recording.cpp
  DEPS
    Eigen3::Eigen urdfdom::urdfdom_model assimp::assimp ${TUDP_BULLET_LIBS} OpenGL::OpenGL ${CMAKE_DL_LIBS}
    fcl ${OMPL_LIBRARIES} Threads::Threads
  SYSTEM_INCLUDES
    ${BULLET_INCLUDE_DIRS} ${OMPL_INCLUDE_DIRS})
