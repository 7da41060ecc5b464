target_sources(stillslam PRIVATE map_file_format.cpp map_encoding.cpp map_decoding.cpp map_file.cpp)
