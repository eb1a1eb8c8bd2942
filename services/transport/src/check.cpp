#include "dds_entity.hpp"
#include "ragmop/transport/error.hpp"

namespace ragmop::transport::detail {

dds_return_t check(dds_return_t rc, const std::string& what) {
    if (rc < 0) throw TransportError(what + ": " + dds_strretcode(rc), rc);
    return rc;
}

}  // namespace ragmop::transport::detail
