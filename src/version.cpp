#include <saltus/version.hpp>

namespace saltus {

const char* version_string() { return SALTUS_VERSION_STRING; }

}  // namespace saltus
