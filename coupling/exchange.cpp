// The exchange maps; conventions in exchange.hpp.
#include "coupling/exchange.hpp"

namespace fjord::coupling {

Frame frame_at_start(double front_x_glacier_m, double terminus_x_dem_m) {
    return Frame{front_x_glacier_m - terminus_x_dem_m};
}

glacier::Drivers force_driver(const melange::IntervalDiagnostics& interval, glacier::Drivers others) {
    const double F = interval.mean_buttressing_force_N_m;
    others.melange_force_N_m = [F](double) { return F; };
    return others;
}

}  // namespace fjord::coupling
