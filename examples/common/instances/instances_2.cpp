// The explicit instantiations of group 2 of the shared configurations (instances.hpp).
#include "instances.hpp"

#define ICEDEM_INSTANCE(...) template class __VA_ARGS__;
ICEDEM_INSTANCES_2(ICEDEM_INSTANCE)
