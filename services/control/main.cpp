// The control service: the cooperative path-following law over DDS (control_node.hpp).
#include "services/control/control_node.hpp"

int main(int argc, char** argv) {
  using namespace cohelm;
  return runtime::service_main<control::Config>(argc, argv, "control", &control::describe, &control::run);
}
