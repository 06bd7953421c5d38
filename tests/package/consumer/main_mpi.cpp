// The installed MPI layer compiles and links through icedem::mpi alone.
#include <cstdio>
#include <icedem/mpi/exchange.hpp>

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  icedem::ParticleStore<double> p;
  p.add({0.5, 0.0, 0.0}, 0.05, 920.0);
  const auto d = icedem::domain::Decomposition::rcb(p.x, icedem::mpi::size_of(MPI_COMM_WORLD));
  const auto t = icedem::mpi::migrate(p, d, MPI_COMM_WORLD);
  std::printf("icedem::mpi: %lld particles sent\n", static_cast<long long>(t.items_sent));
  MPI_Finalize();
  return 0;
}
