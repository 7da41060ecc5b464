# Project code is built with strict warnings; third-party headers are SYSTEM includes.
add_library(stillslam_warnings INTERFACE)
target_compile_options(stillslam_warnings INTERFACE -Wall -Wextra -Werror
  # GCC 12's -Wrestrict fires falsely inside libstdc++'s std::string concatenation at -O3
  # (GCC bug 105329); nothing in our code is affected by turning that one check off.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

add_library(stillslam_sanitizers INTERFACE)
if(STILLSLAM_SANITIZE)
  target_compile_options(stillslam_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(stillslam_sanitizers INTERFACE -fsanitize=address,undefined)
endif()
if(STILLSLAM_SANITIZE_THREAD)
  if(STILLSLAM_SANITIZE)
    message(FATAL_ERROR "ThreadSanitizer cannot be combined with AddressSanitizer: pick one")
  endif()
  target_compile_options(stillslam_sanitizers INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(stillslam_sanitizers INTERFACE -fsanitize=thread)
endif()
