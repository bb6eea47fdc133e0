# @brief Finds every third-party dependency once, working around the Debian 12 traps.
#
# See docs/building.md ("Debian 12 traps"). In short:
#  1. PCL's imported targets carry VTK::GUISupportQt (Qt5): stripped below, and PCL components
#     are always linked one by one, never through ${PCL_LIBRARIES}.
#  2. Debian's VTK needs MPI::MPI_C: find MPI (C) before VTK.
#  3. OpenCV highgui links Qt5: only core, imgproc and imgcodecs are used.
#  4. VTK is GLX-only and its Qt widget is Qt5-only: the Qt6 bridge is ours (widgets/).

#  5. Finding PCL loads VTK's Qt5 module and so Qt5's config; Qt5 and Qt6 would both define the
#     versionless Qt::Core. Versionless targets are switched off; use Qt6:: names.
set(QT_NO_CREATE_VERSIONLESS_TARGETS ON)

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nanoflann 1.4 REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)  # SHA-256 of batch inputs

find_package(MPI REQUIRED COMPONENTS C)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonColor CommonTransforms
  FiltersCore FiltersSources FiltersGeneral
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation
  InteractionStyle InteractionWidgets)

find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search octree filters features
  sample_consensus segmentation registration)
foreach(pcl_target IN ITEMS pcl_common pcl_io pcl_io_ply pcl_kdtree pcl_search pcl_octree pcl_filters
                          pcl_features pcl_sample_consensus pcl_segmentation pcl_registration pcl_2d)
  if(TARGET ${pcl_target})
    get_target_property(pcl_links ${pcl_target} INTERFACE_LINK_LIBRARIES)
    if(pcl_links)
      list(REMOVE_ITEM pcl_links VTK::GUISupportQt VTK::RenderingQt VTK::ViewsQt)
      set_target_properties(${pcl_target} PROPERTIES INTERFACE_LINK_LIBRARIES "${pcl_links}")
    endif()
  endif()
endforeach()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d OPTIONAL_COMPONENTS aruco)

# Planning: FCL (collision checking; its config pulls octomap and libccd) and OMPL (RRT-Connect).
find_package(fcl 0.7 REQUIRED)
find_package(ompl 1.5 REQUIRED)
if(NOT TARGET pomeseg_ompl)
  add_library(pomeseg_ompl INTERFACE)
  target_include_directories(pomeseg_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
  target_link_libraries(pomeseg_ompl INTERFACE ${OMPL_LIBRARIES})
  add_library(pomeseg::ompl ALIAS pomeseg_ompl)
endif()

if(POMESEG_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Concurrent Test)
endif()
if(POMESEG_BUILD_TESTS)
  find_package(GTest 1.12 REQUIRED)
endif()
if(POMESEG_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
