// The explicit instantiations of group 4 of the shared configurations (instances.hpp).
#include "instances.hpp"

#define ICEDEM_INSTANCE(...) template class __VA_ARGS__;
ICEDEM_INSTANCES_4(ICEDEM_INSTANCE)
