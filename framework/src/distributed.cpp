#include "lida/distributed.hpp"

namespace lida {

bool mpi_built() { return false; }
int process_rank() { return 0; }
int process_count() { return 1; }

}  // namespace lida
