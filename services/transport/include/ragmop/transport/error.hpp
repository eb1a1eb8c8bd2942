// Transport failures. Every negative dds_return_t becomes a TransportError in exactly
// one place (src/check.cpp), with the operation and dds_strretcode's text.
#pragma once

#include <stdexcept>
#include <string>

namespace ragmop::transport {

class TransportError : public std::runtime_error {
public:
    TransportError(const std::string& what, int code) : std::runtime_error(what), code_(code) {}
    int code() const { return code_; }  // the dds_return_t

private:
    int code_;
};

}  // namespace ragmop::transport
