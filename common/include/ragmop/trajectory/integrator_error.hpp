// The integrator's own error type: a SUNDIALS/CVODE call that failed (allocation, set-up,
// a negative return flag), converted in one place (engine.cpp's check_flag). A trajectory
// that merely cannot finish is not an error but a typed failure of its FlightResult.
#pragma once

#include <stdexcept>
#include <string>

namespace ragmop {

class IntegratorError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace ragmop
