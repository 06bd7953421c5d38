// The explicit instantiations of group 1 of the shared configurations (instances.hpp).
#include "instances.hpp"

#define ICEDEM_INSTANCE(...) template class __VA_ARGS__;
ICEDEM_INSTANCES_1(ICEDEM_INSTANCE)
