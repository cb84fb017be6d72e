// A controller that calls one look-up of a power-optimal header: its object
// must hold that look-up's table and not the other (tests/footprint_check.cmake
// reads the symbols): the header holds each table as a template variable,
// instantiated only where used.
#include "radial8_power/radial8_power_power_optimal.hpp"

ambc::radial8_power::Currents<double> controller_currents(const ambc::radial8_power::Position<double>& force) {
    return ambc::radial8_power::power_optimal::currents_optimal(force);
}
