#pragma once

#include <cstdint>
#include <initializer_list>
#include <set>
#include <string>
#include <vector>

// The ISO 10303-21 (STEP physical file) encoding that IFC files use, and IFC's compressed GUIDs.
namespace floorscan::exporter::step {

// Entity instances numbered in the order they are added; text() is the whole file.
class StepFile {
public:
    // Adds "#n=TYPE(attributes);" and returns n.
    int add(const std::string& type, std::initializer_list<std::string> attributes);
    int add(const std::string& type, const std::vector<std::string>& attributes);
    // description: FILE_DESCRIPTION's view definition; timestamp: FILE_NAME's time stamp.
    std::string text(const std::string& file_name, const std::string& description,
                     const std::string& timestamp, const std::string& originating_system) const;
    std::size_t size() const { return lines_.size(); }

private:
    std::vector<std::string> lines_;
};

// Attribute values (ISO 10303-21, 6.4).
inline constexpr const char* kUnset = "$";    // an optional attribute left out
inline constexpr const char* kDerived = "*";  // an attribute a subtype derives
std::string ref(int id);
std::string refs(const std::vector<int>& ids);
std::string real(double value);  // always with a decimal point: "2.", "0.15", "1.E-05"
std::string integer(long long value);
// A string, quotes doubled, backslashes escaped, anything outside printable ASCII as \X2\...\X0\.
std::string text(const std::string& utf8);
std::string enumeration(const std::string& name);         // ".NAME."
std::string reals(std::initializer_list<double> values);  // "(1.,2.,3.)"
std::string list(const std::vector<std::string>& values);
std::string typed(const std::string& type, const std::string& value);  // "IFCLABEL('x')"

// IFC GlobalId: a 128-bit number as 22 characters of IFC's base-64 alphabet
// (0-9, A-Z, a-z, _ and $; the first character carries 2 bits). The number comes from a hash of
// `key`, so the same key always gives the same GlobalId; Guids hands out distinct ones.
std::string ifc_guid(const std::string& key);

class Guids {
public:
    explicit Guids(std::string seed) : seed_(std::move(seed)) {}
    // The GlobalId of `key` under the seed; a key asked for twice gets a distinct second one.
    std::string operator()(const std::string& key);

private:
    std::string seed_;
    std::set<std::string> used_;
};

}  // namespace floorscan::exporter::step
