#include "security.hpp"

#include <filesystem>
#include <initializer_list>

#include "ragmop/transport/error.hpp"

namespace ragmop::transport {

namespace fs = std::filesystem;

namespace {

// The folder of Debian's libdds_security_{auth,ac,crypto}.so (libddsc0debian), found by
// CMake: the plugins are not on the loader's default path, so they are named in full.
constexpr const char* kPluginDir = RAGMOP_DDS_SECURITY_PLUGIN_DIR;

const char* role_name(Role role) {
    switch (role) {
        case Role::Coordinator: return "coordinator";
        case Role::Worker: return "worker";
        case Role::Client: return "client";
    }
    return "client";
}

constexpr std::initializer_list<const char*> kIdentityFiles = {"cert.pem",           "key.pem",        "identity_ca.pem",
                                                               "permissions_ca.pem", "governance.p7s", "permissions.p7s"};

// XML text escapes for a path inside an element.
std::string xml_escaped(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '&') out += "&amp;";
        else if (c == '<') out += "&lt;";
        else if (c == '>') out += "&gt;";
        else out += c;
    }
    return out;
}

}  // namespace

std::string secure_identity_dir(const DomainOptions& options) {
    const std::string hint = " (make a test PKI with docker/make-test-pki.sh DIR; README \"Security\")";
    std::error_code ec;
    const fs::path base = fs::absolute(options.secure_dir, ec);
    if (ec || !fs::is_directory(base))
        throw TransportError("--secure " + options.secure_dir + ": not a folder" + hint, 0);
    const fs::path dir = fs::exists(base / "cert.pem") ? base : base / role_name(options.role);
    for (const char* f : kIdentityFiles)
        if (!fs::is_regular_file(dir / f))
            throw TransportError("--secure " + options.secure_dir + ": " + (dir / f).string() + " not found (the " +
                                     role_name(options.role) + " identity)" + hint,
                                 0);
    return dir.string();
}

namespace detail {

std::string security_config_fragment(const DomainOptions& options) {
    if (std::string(kPluginDir).empty())
        throw TransportError("--secure: this build found no Cyclone DDS Security plugins (libdds_security_auth.so); "
                             "install cyclonedds-dev (docker/install-deps.sh) and rebuild",
                             0);
    const fs::path dir = secure_identity_dir(options);
    // Cyclone splits a configuration list at commas.
    if (dir.string().find(',') != std::string::npos)
        throw TransportError("--secure " + options.secure_dir + ": the path must not contain a comma", 0);
    const std::string plugins = kPluginDir;
    for (const char* p : {"libdds_security_auth.so", "libdds_security_ac.so", "libdds_security_crypto.so"})
        if (!fs::is_regular_file(fs::path(plugins) / p))
            throw TransportError("--secure: Cyclone DDS Security plugin " + plugins + "/" + p +
                                     " not found; install cyclonedds-dev (docker/install-deps.sh)",
                                 0);
    auto uri = [&](const char* f) { return "file:" + xml_escaped((dir / f).string()); };
    auto lib = [&](const char* name, const char* init, const char* fini) {
        return "<Library path=\"" + xml_escaped(plugins) + "/" + name + "\" initFunction=\"" + init +
               "\" finalizeFunction=\"" + fini + "\"/>";
    };
    return "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\"><Security>"
           "<Authentication>" +
           lib("libdds_security_auth.so", "init_authentication", "finalize_authentication") +
           "<IdentityCA>" + uri("identity_ca.pem") + "</IdentityCA>"
           "<IdentityCertificate>" + uri("cert.pem") + "</IdentityCertificate>"
           "<PrivateKey>" + uri("key.pem") + "</PrivateKey>"
           "</Authentication><AccessControl>" +
           lib("libdds_security_ac.so", "init_access_control", "finalize_access_control") +
           "<PermissionsCA>" + uri("permissions_ca.pem") + "</PermissionsCA>"
           "<Governance>" + uri("governance.p7s") + "</Governance>"
           "<Permissions>" + uri("permissions.p7s") + "</Permissions>"
           "</AccessControl><Cryptographic>" +
           lib("libdds_security_crypto.so", "init_crypto", "finalize_crypto") +
           "</Cryptographic></Security></Domain></CycloneDDS>";
}

}  // namespace detail

}  // namespace ragmop::transport
