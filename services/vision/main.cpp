// The vision service: camera frames -> path observations over DDS (vision_node.hpp).
#include "services/vision/vision_node.hpp"

int main(int argc, char** argv) {
  using namespace cohelm;
  return runtime::service_main<vision::Config>(argc, argv, "vision", &vision::describe, &vision::run);
}
