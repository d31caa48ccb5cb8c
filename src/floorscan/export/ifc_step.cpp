#include "floorscan/export/ifc_step.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace floorscan::exporter::step {

int StepFile::add(const std::string& type, std::initializer_list<std::string> attributes) {
    return add(type, std::vector<std::string>(attributes));
}

int StepFile::add(const std::string& type, const std::vector<std::string>& attributes) {
    const int id = static_cast<int>(lines_.size()) + 1;
    std::string line = "#" + std::to_string(id) + "=" + type + "(";
    for (std::size_t i = 0; i < attributes.size(); ++i) {
        if (i) line += ",";
        line += attributes[i];
    }
    line += ");\n";
    lines_.push_back(std::move(line));
    return id;
}

std::string StepFile::text(const std::string& file_name, const std::string& description,
                           const std::string& timestamp,
                           const std::string& originating_system) const {
    std::ostringstream out;
    out << "ISO-10303-21;\nHEADER;\n";
    out << "FILE_DESCRIPTION((" << step::text(description) << "),'2;1');\n";
    // name, time stamp, author, organisation, preprocessor, originating system, authorisation
    out << "FILE_NAME(" << step::text(file_name) << "," << step::text(timestamp) << ",(''),(''),"
        << step::text(originating_system) << "," << step::text(originating_system) << ",'');\n";
    out << "FILE_SCHEMA(('IFC4'));\nENDSEC;\nDATA;\n";
    for (const auto& line : lines_) out << line;
    out << "ENDSEC;\nEND-ISO-10303-21;\n";
    return out.str();
}

std::string ref(int id) { return "#" + std::to_string(id); }

std::string refs(const std::vector<int>& ids) {
    std::string out = "(";
    for (std::size_t i = 0; i < ids.size(); ++i) out += (i ? "," : "") + ref(ids[i]);
    return out + ")";
}

std::string real(double value) {
    if (!std::isfinite(value) || std::abs(value) < 1e-12) return "0.";
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.12G", value);
    std::string s = buf;
    const auto e = s.find('E');
    const std::string mantissa = s.substr(0, e);
    if (mantissa.find('.') == std::string::npos)
        s.insert(e == std::string::npos ? s.size() : e, ".");
    return s;
}

std::string integer(long long value) { return std::to_string(value); }

namespace {

// Decodes one UTF-8 sequence at s[i]; bad bytes become U+FFFD.
unsigned next_code_point(const std::string& s, std::size_t& i) {
    const auto c = static_cast<unsigned char>(s[i]);
    std::size_t len = c < 0x80         ? 1
                      : (c >> 5) == 6  ? 2
                      : (c >> 4) == 14 ? 3
                      : (c >> 3) == 30 ? 4
                                       : 0;
    if (len == 0 || i + len > s.size()) {
        ++i;
        return 0xFFFD;
    }
    unsigned code = len == 1 ? c : c & (0x7F >> len);
    for (std::size_t k = 1; k < len; ++k) {
        const auto cc = static_cast<unsigned char>(s[i + k]);
        if ((cc & 0xC0) != 0x80) {
            ++i;
            return 0xFFFD;
        }
        code = (code << 6) | (cc & 0x3F);
    }
    i += len;
    return code;
}

}  // namespace

std::string text(const std::string& utf8) {
    std::string out = "'";
    std::string wide;  // UTF-16 code units of a run outside ASCII, as hex
    auto flush = [&] {
        if (!wide.empty()) out += "\\X2\\" + wide + "\\X0\\";
        wide.clear();
    };
    for (std::size_t i = 0; i < utf8.size();) {
        unsigned code = next_code_point(utf8, i);
        if (code >= 0x20 && code < 0x7F) {
            flush();
            if (code == '\'')
                out += "''";
            else if (code == '\\')
                out += "\\\\";
            else
                out += static_cast<char>(code);
            continue;
        }
        if (code < 0x20 || code == 0x7F) code = ' ';
        char buf[16];
        if (code > 0xFFFF) {
            code -= 0x10000;
            std::snprintf(buf, sizeof buf, "%04X%04X", 0xD800 + (code >> 10),
                          0xDC00 + (code & 0x3FF));
        } else {
            std::snprintf(buf, sizeof buf, "%04X", code);
        }
        if (code == ' ') {
            flush();
            out += ' ';
        } else {
            wide += buf;
        }
    }
    flush();
    return out + "'";
}

std::string enumeration(const std::string& name) { return "." + name + "."; }

std::string reals(std::initializer_list<double> values) {
    std::string out = "(";
    bool first = true;
    for (double v : values) {
        out += (first ? "" : ",") + real(v);
        first = false;
    }
    return out + ")";
}

std::string list(const std::vector<std::string>& values) {
    std::string out = "(";
    for (std::size_t i = 0; i < values.size(); ++i) out += (i ? "," : "") + values[i];
    return out + ")";
}

std::string typed(const std::string& type, const std::string& value) {
    return type + "(" + value + ")";
}

namespace {

std::uint64_t fnv1a(const std::string& s, std::uint64_t basis) {
    std::uint64_t h = basis;
    for (unsigned char c : s) {
        h ^= c;
        h *= 0x100000001b3ull;
    }
    return h;
}

std::uint64_t mix(std::uint64_t z) {  // splitmix64's finaliser
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

}  // namespace

std::string ifc_guid(const std::string& key) {
    // 128 bits from two independent 64-bit hashes, marked as a version-8 (custom) UUID
    // (RFC 9562): IFC GlobalIds are UUIDs.
    std::uint64_t hi = mix(fnv1a(key, 0xcbf29ce484222325ull));
    std::uint64_t lo = mix(fnv1a(key, 0x84222325cbf29ce4ull) ^ hi);
    hi = (hi & ~0xF000ull) | 0x8000ull;
    lo = (lo & 0x3FFFFFFFFFFFFFFFull) | 0x8000000000000000ull;
    static constexpr const char* kDigits =
        "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_$";
    unsigned __int128 v = (static_cast<unsigned __int128>(hi) << 64) | lo;
    std::string out(22, '0');
    for (int i = 21; i >= 0; --i) {
        out[static_cast<std::size_t>(i)] = kDigits[static_cast<unsigned>(v & 63)];
        v >>= 6;
    }
    return out;
}

std::string Guids::operator()(const std::string& key) {
    std::string full = seed_ + "\n" + key;
    std::string guid = ifc_guid(full);
    for (int n = 2; !used_.insert(guid).second; ++n)
        guid = ifc_guid(full + "\n" + std::to_string(n));
    return guid;
}

}  // namespace floorscan::exporter::step
