target_sources(stillslam PRIVATE snapshots.cpp snapshot_board.cpp snapshot_publisher.cpp
                                 frame_picture.cpp live_content.cpp recorded_run.cpp
                                 viewer_server.cpp live_viewer.cpp three_js.cpp run_scene.cpp)
target_include_directories(stillslam SYSTEM PRIVATE ${STILLSLAM_HTTPLIB_INCLUDE_DIR})
target_link_libraries(stillslam PUBLIC ${STILLSLAM_HTTPLIB_LIBRARY})

# The page, its script and style are compiled into the binary (viewer_assets.hpp), with the
# scripts report.html embeds.
set(viewer_asset_files
  index_html=${CMAKE_CURRENT_SOURCE_DIR}/assets/index.html
  viewer_css=${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer.css
  page_probe_js=${CMAKE_CURRENT_SOURCE_DIR}/assets/page_probe.js
  viewer_js=${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer.js
  map_scene_js=${CMAKE_CURRENT_SOURCE_DIR}/assets/map_scene.js
  report_js=${CMAKE_CURRENT_SOURCE_DIR}/assets/report.js)
set(viewer_asset_sources)
foreach(asset IN LISTS viewer_asset_files)
  string(REPLACE "=" ";" pair "${asset}")
  list(GET pair 1 path)
  list(APPEND viewer_asset_sources ${path})
endforeach()
string(REPLACE ";" "|" viewer_asset_argument "${viewer_asset_files}")
set(viewer_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
add_custom_command(
  OUTPUT ${viewer_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${viewer_assets_cpp} -DNAMESPACE=stillslam::viewer_assets
          -DASSETS=${viewer_asset_argument} -P ${PROJECT_SOURCE_DIR}/cmake/EmbedAssets.cmake
  DEPENDS ${viewer_asset_sources} ${PROJECT_SOURCE_DIR}/cmake/EmbedAssets.cmake
  COMMENT "Embedding the viewer's page"
  VERBATIM)
# The command's rule belongs to this folder: a target here runs it, and the library (made one
# folder up) waits for that target before compiling the generated file.
add_custom_target(stillslam_viewer_assets DEPENDS ${viewer_assets_cpp})
set_source_files_properties(${viewer_assets_cpp} TARGET_DIRECTORY stillslam PROPERTIES GENERATED TRUE)
target_sources(stillslam PRIVATE ${viewer_assets_cpp})
add_dependencies(stillslam stillslam_viewer_assets)
