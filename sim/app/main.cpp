#include "sim/app/app.h"

int main(int argc, char** argv) {
  return ofn::app::main_with_args(argc, argv);
}
