#pragma once
// A flight's history in HDF5 (simulate's runs/<k>/ groups and grasp's flight/): time, states,
// references, rotor forces, estimates, errors, thrust, saturation and the FEM load's solves.
#include <string>

#include "softdrone/control/simulator.hpp"
#include "softdrone/io/hdf5_file.hpp"

namespace softdrone::cli {

// Writes R's columns under the group prefix G (ending in '/').
void write_run_history(Hdf5File& h5, const std::string& g, const SimulationResult& r);

}  // namespace softdrone::cli
