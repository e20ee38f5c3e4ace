# smx_view: a topic's next message to PNG. `smx view ...` execs this binary, so OpenCV stays out of `smx`.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(smx_view main.cpp)
target_link_libraries(smx_view PRIVATE smx_framework smx_evaluator opencv_core opencv_imgproc opencv_imgcodecs
  CLI11::CLI11)
smx_warnings(smx_view)
