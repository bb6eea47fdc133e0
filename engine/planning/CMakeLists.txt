pomeseg_engine_module(planning
  SOURCES chomp_planner.cpp collision_checker.cpp distance_field.cpp gpmp2_planner.cpp hinge_qp.cpp obstacle_cost.cpp
          collision_free_ik.cpp planner.cpp planner_names.cpp planning_scene.cpp ranked_planner.cpp robot_body.cpp rrt_connect_planner.cpp time_parameterization.cpp viewpoint_planner.cpp
          trajopt_planner.cpp workcell.cpp
  PUBLIC_DEPS pomeseg::core pomeseg::robot
  PRIVATE_DEPS fcl pomeseg::ompl pomeseg::io nlohmann_json::nlohmann_json Threads::Threads pcl_common pcl_sample_consensus pcl_segmentation)
