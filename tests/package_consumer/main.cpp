// Prints the x force of one independent current at the nominal position, so
// the test can see a spec change arrive through the build.
#include <cstdio>

#include "consumer_bearing/consumer_bearing.hpp"

int main() {
    namespace bearing = ambc::consumer_bearing;
    bearing::Currents<> currents{};
    currents[0] = 1.0;
    const auto f = bearing::force(currents, bearing::nominal_position<>);
    std::printf("turns %.1f force_x %.9g\n", bearing::pole_turns<>[0], f[bearing::dof::x]);
    return 0;
}
