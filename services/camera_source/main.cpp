// camera_source: the vehicle's H.264 RTP camera stream -> camera/image. See camera_source_node.hpp.
#include "services/camera_source/camera_source_node.hpp"

int main(int argc, char** argv) {
  using namespace cohelm;
  return runtime::service_main<camera_source::Config>(argc, argv, "camera_source", &camera_source::describe,
                                                      &camera_source::run);
}
