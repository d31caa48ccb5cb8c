#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "floorscan/io/e57_pages.h"
#include "floorscan/io/e57_xml.h"

// The compressed vector binary section of a scan's points (ASTM E2807, 9): a 32-byte section
// header, then packets. Data packets carry one bytestream per prototype field; the bit-pack
// codec stores each field's values back to back, least significant bit first, as one continuous
// bit stream across the packets.
namespace floorscan::io::e57 {

// Unpacks `count` values of `bits` bits (1..64) starting at bit `bit` of `bytes` into `raw`.
// `bytes` must stay readable for 8 bytes past the last value (the loads are whole words).
void unpack_bits(const std::uint8_t* bytes, std::uint64_t bit, unsigned bits, std::size_t count,
                 std::uint64_t* raw);

// Decodes the fields of one compressed vector. Each field is read from its own packet cursor,
// so a writer that puts one field's bytes ahead of another's is read with bounded memory: the
// buffers hold one packet per field plus a small cache of packets.
class VectorReader {
public:
    // `label` names the scan in error messages.
    VectorReader(const PagedFile& file, const ScanHeader& scan, std::string label);

    // The next `n` values of field `index`, as numbers: integers are minimum + raw, scaled
    // integers (minimum + raw) * scale + offset, floats as stored.
    void read(std::size_t index, double* out, std::size_t n);

    std::uint64_t section_logical() const { return start_; }

private:
    struct Packet {
        std::uint64_t logical = ~0ull;
        std::uint32_t length = 0;
        std::uint8_t type = 0;
        std::vector<std::uint32_t> stream_offset, stream_length;
        std::vector<std::uint8_t> bytes;
        std::uint64_t used = 0;
    };
    struct Stream {
        std::uint64_t next_packet = 0;    // logical offset of the next packet to look at
        std::vector<std::uint8_t> bytes;  // unread bytes of this field, then 8 zero bytes
        std::size_t size = 0;             // bytes held, without the padding
        std::uint64_t bit = 0;            // read position in bits from bytes[0]
        std::uint64_t values = 0;         // values decoded so far
    };

    void read_section_header();
    const Packet& packet_at(std::uint64_t logical);
    void load_packet(Packet& p, std::uint64_t logical);
    void refill(std::size_t index);
    [[noreturn]] void fail(std::uint64_t logical, const std::string& detail) const;

    const PagedFile& file_;
    const ScanHeader& scan_;
    std::string label_;
    std::uint64_t start_ = 0, end_ = 0, data_ = 0;  // logical offsets
    std::vector<Stream> streams_;
    std::vector<Packet> cache_;
    std::uint64_t tick_ = 0;
    std::vector<std::uint64_t> raw_;
};

}  // namespace floorscan::io::e57
