// The explicit instantiations of group 3 of the shared configurations (instances.hpp).
#include "instances.hpp"

#define ICEDEM_INSTANCE(...) template class __VA_ARGS__;
ICEDEM_INSTANCES_3(ICEDEM_INSTANCE)
