pomeseg_engine_module(batch
  SOURCES manifest.cpp file_digest.cpp item_plan.cpp provenance.cpp child_process.cpp batch_folder.cpp batch_runner.cpp
          batch_collect.cpp slurm_jobs.cpp
  PUBLIC_DEPS pomeseg::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS pomeseg::io pomeseg::scan pomeseg::segmentation pomeseg::eval OpenSSL::Crypto Threads::Threads)
