// "Hosts" for the multi-host service tests (network rule: the test creates and removes
// them): network namespaces TAG-c, TAG-w1 ... TAG-wN (three hosts by default: two
// worker hosts); TAG-c holds a bridge at SUBNET.1 and is joined to each worker namespace
// (SUBNET.2, SUBNET.3, ...) by a veth pair (coordinator side c1, c2, ...). Cyclone DDS
// configurations for them name one address each, with multicast off and every host's
// address as a unicast peer.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace ragmop::test {

class HostNet {
public:
    static int sh(const std::string& cmd) { return std::system((cmd + " >/dev/null 2>&1").c_str()); }

    HostNet(const std::string& tag, std::string subnet, int host_count = 3) : subnet_(std::move(subnet)) {
        names_.push_back(tag + "-c");
        for (int w = 1; w < host_count; ++w) names_.push_back(tag + "-w" + std::to_string(w));
        ip_ = std::filesystem::exists("/usr/sbin/ip") ? "/usr/sbin/ip" : "/sbin/ip";
        remove();
        if (sh("ip netns add " + names_[0]) != 0) {
            failure_ = "cannot create network namespaces here (needs root and iproute2)";
            return;
        }
        const std::string& c = names_[0];
        std::vector<std::string> setup;
        for (std::size_t w = 1; w < names_.size(); ++w) setup.push_back("ip netns add " + names_[w]);
        setup.insert(setup.end(), {"ip -n " + c + " link add br0 type bridge", "ip -n " + c + " link set br0 up",
                                   "ip -n " + c + " addr add " + address(0) + "/24 dev br0",
                                   "ip -n " + c + " link set lo up"});
        for (int w = 1; w < hosts(); ++w) {
            const std::string& n = names_[static_cast<std::size_t>(w)];
            const std::string veth = link(w);
            setup.insert(setup.end(), {"ip -n " + c + " link add " + veth + " type veth peer name eth0 netns " + n,
                                       "ip -n " + c + " link set " + veth + " master br0",
                                       "ip -n " + c + " link set " + veth + " up",
                                       "ip -n " + n + " addr add " + address(w) + "/24 dev eth0",
                                       "ip -n " + n + " link set eth0 up", "ip -n " + n + " link set lo up"});
        }
        for (const auto& cmd : setup) {
            if (sh(cmd) != 0) {
                failure_ = "cannot set up namespaces (" + cmd + " failed)";
                return;
            }
        }
    }
    ~HostNet() { remove(); }
    HostNet(const HostNet&) = delete;
    HostNet& operator=(const HostNet&) = delete;

    int hosts() const { return static_cast<int>(names_.size()); }

    // Empty when every namespace and link is up, else why not (the test skips).
    const std::string& failure() const { return failure_; }
    // Host 0 is the coordinator's, 1 ... hosts() - 1 the workers'.
    const std::string& name(int host) const { return names_.at(static_cast<std::size_t>(host)); }
    std::string address(int host) const { return subnet_ + "." + std::to_string(host + 1); }
    // The coordinator-side end of worker `w`'s veth pair (take it down to cut the link).
    static std::string link(int w) { return "c" + std::to_string(w); }
    // A command prefix that runs a program on `host`.
    std::vector<std::string> exec(int host) const { return {ip_, "netns", "exec", name(host)}; }

    // A Cyclone configuration for `host`, written into `dir`; `discovery` adds elements
    // to <Discovery> (e.g. a short SPDPInterval).
    std::string dds_config(const std::filesystem::path& dir, int host, const std::string& discovery = "") const {
        const auto p = dir / ("dds-" + address(host) + ".xml");
        std::ofstream f(p);
        f << "<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain Id=\"any\"><General>"
             "<Interfaces><NetworkInterface address=\"" << address(host) << "\"/></Interfaces>"
             "<AllowMulticast>false</AllowMulticast></General><Discovery>"
             "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>8</MaxAutoParticipantIndex>"
          << discovery << "<Peers>";
        for (int h = 0; h < hosts(); ++h) f << "<Peer address=\"" << address(h) << "\"/>";
        f << "</Peers></Discovery></Domain></CycloneDDS>\n";
        return p.string();
    }

private:
    void remove() const {
        for (const auto& n : names_) sh("ip netns del " + n);
    }

    std::vector<std::string> names_;
    std::string subnet_;
    std::string ip_;
    std::string failure_;
};

// The three-host network of the original multi-host tests.
using ThreeHostNet = HostNet;

}  // namespace ragmop::test
