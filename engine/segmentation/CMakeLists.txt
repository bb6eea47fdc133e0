pomeseg_engine_module(segmentation
  SOURCES
    baseline.cpp free_space.cpp free_space_map.cpp fruit_birth_death.cpp gpis_component.cpp gpis_model.cpp incremental_cholesky.cpp part_observation_set.cpp part_observations.cpp
    new_fruit.cpp posterior.cpp sampler.cpp segmentation.cpp segmentation_config.cpp segmentation_reader.cpp shape_prior.cpp shape_sampler.cpp surface.cpp synthetic_parts.cpp
  PUBLIC_DEPS pomeseg::core pomeseg::perception nlohmann_json::nlohmann_json
  PRIVATE_DEPS pomeseg::io pcl_common pcl_search pcl_kdtree pcl_segmentation pcl_sample_consensus pcl_filters pcl_octree Threads::Threads)
