#include "ragmop/io/text_file.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace ragmop {

std::string read_text_file(const std::filesystem::path& path) {
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot open " + path.string() + " for writing");
    f << text;
    f.flush();
    if (!f) throw std::runtime_error("writing " + path.string() + " failed");
}

}  // namespace ragmop
