#pragma once
// The simulation configurations the in-tree programs, tests and benchmarks share, compiled once
// per build (the icedem_instances library, instances_<k>.cpp) instead of once in every
// translation unit that runs them: an explicit-instantiation declaration for each. The library's
// sim/simulation.hpp includes this file when ICEDEM_EXTERN_INSTANCES_HEADER names it (the
// in-tree targets that link icedem_instances); a user of the installed library never sees it.
#include <icedem/bond/parallel_bond.hpp>
#include <icedem/broadphase/cell_list.hpp>
#include <icedem/contact/linear.hpp>
#include <icedem/forces/damping.hpp>
#include <icedem/forces/water.hpp>
#include <icedem/sim/simulation.hpp>

// X(config): every shared configuration, in the groups the instance files compile.
#define ICEDEM_INSTANCES_1(X)                                                                    \
  X(icedem::Simulation<double, icedem::LinearContact<double>,                                    \
                       icedem::ParallelBond<double, icedem::MohrCoulomb<double>>,                \
                       icedem::CellList, icedem::CellWater<double>, icedem::NoDamping,           \
                       icedem::VelocityVerlet>)                                                  \
  X(icedem::Simulation<double, icedem::LinearContact<double>,                                    \
                       icedem::ParallelBond<double, icedem::MohrCoulomb<double>>,                \
                       icedem::CellList, icedem::CellWater<double>, icedem::LocalDamping,        \
                       icedem::VelocityVerlet>)                                                  \
  X(icedem::Simulation<double, icedem::LinearContact<double>, icedem::NoBonds, icedem::CellList, \
                       icedem::NoBodyForce<double>, icedem::NoDamping, icedem::VelocityVerlet>)
#define ICEDEM_INSTANCES_2(X)                                                                     \
  X(icedem::Simulation<double, icedem::LinearContact<double>,                                     \
                       icedem::ParallelBond<double, icedem::MohrCoulomb<double>>,                 \
                       icedem::CellList, icedem::NoBodyForce<double>, icedem::LocalDamping,       \
                       icedem::VelocityVerlet>)                                                   \
  X(icedem::Simulation<float, icedem::LinearContact<float>,                                       \
                       icedem::ParallelBond<float, icedem::MohrCoulomb<float>>, icedem::CellList, \
                       icedem::NoBodyForce<float>, icedem::LocalDamping, icedem::VelocityVerlet>) \
  X(icedem::Simulation<double, icedem::LinearContact<double>,                                     \
                       icedem::ParallelBond<double, icedem::MohrCoulomb<double>>,                 \
                       icedem::CellList, icedem::NoBodyForce<double>, icedem::NoDamping,          \
                       icedem::VelocityVerlet>)
#define ICEDEM_INSTANCES_3(X)                                                                      \
  X(icedem::Simulation<double, icedem::LinearContact<double>,                                      \
                       icedem::ParallelBond<double, icedem::TensionShear<double>>,                 \
                       icedem::CellList, icedem::NoBodyForce<double>, icedem::LocalDamping,        \
                       icedem::VelocityVerlet>)                                                    \
  X(icedem::Simulation<float, icedem::LinearContact<float>,                                        \
                       icedem::ParallelBond<float, icedem::TensionShear<float>>, icedem::CellList, \
                       icedem::NoBodyForce<float>, icedem::LocalDamping, icedem::VelocityVerlet>)  \
  X(icedem::Simulation<double, icedem::LinearContact<double>,                                      \
                       icedem::ParallelBond<double, icedem::TensionShear<double>>,                 \
                       icedem::CellList, icedem::NoBodyForce<double>, icedem::NoDamping,           \
                       icedem::VelocityVerlet>)
#define ICEDEM_INSTANCES_4(X)                                                                      \
  X(icedem::Simulation<float, icedem::LinearContact<float>,                                        \
                       icedem::ParallelBond<float, icedem::MohrCoulomb<float>>, icedem::CellList,  \
                       icedem::NoBodyForce<float>, icedem::NoDamping, icedem::VelocityVerlet>)     \
  X(icedem::Simulation<double, icedem::NoContact<double>,                                          \
                       icedem::ParallelBond<double, icedem::MohrCoulomb<double>>,                  \
                       icedem::NoBroadphase, icedem::NoBodyForce<double>, icedem::NoDamping,       \
                       icedem::VelocityVerlet>)                                                    \
  X(icedem::Simulation<double, icedem::LinearContact<double>,                                      \
                       icedem::ParallelBond<double, icedem::NeverBreak<double>>, icedem::CellList, \
                       icedem::NoBodyForce<double>, icedem::NoDamping, icedem::VelocityVerlet>)

#define ICEDEM_EXTERN_INSTANCE(...) extern template class __VA_ARGS__;
ICEDEM_INSTANCES_1(ICEDEM_EXTERN_INSTANCE)
ICEDEM_INSTANCES_2(ICEDEM_EXTERN_INSTANCE)
ICEDEM_INSTANCES_3(ICEDEM_EXTERN_INSTANCE)
ICEDEM_INSTANCES_4(ICEDEM_EXTERN_INSTANCE)
#undef ICEDEM_EXTERN_INSTANCE
