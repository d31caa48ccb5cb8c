#include "floorscan/io/e57_vector.h"

#include <algorithm>
#include <cstring>

#include "floorscan/core/error.h"

namespace floorscan::io::e57 {

namespace {

constexpr std::size_t kSectionHeader = 32;
constexpr std::size_t kMaxCachedPackets = 16;
constexpr std::size_t kDecodeBlock = 4096;  // raw values unpacked at a time

template <typename T>
T load_le(const std::uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

// Integers of 1..56 bits: one unaligned 64-bit load holds the value whatever its bit offset.
void unpack_narrow(const std::uint8_t* bytes, std::uint64_t bit, unsigned bits, std::size_t count,
                   std::uint64_t* raw) {
    const std::uint64_t mask = (std::uint64_t{1} << bits) - 1;
    for (std::size_t i = 0; i < count; ++i, bit += bits) {
        raw[i] = (load_le<std::uint64_t>(bytes + (bit >> 3)) >> (bit & 7)) & mask;
    }
}

// Integers of 57..64 bits may straddle nine bytes.
void unpack_wide(const std::uint8_t* bytes, std::uint64_t bit, unsigned bits, std::size_t count,
                 std::uint64_t* raw) {
    const std::uint64_t mask = bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
    for (std::size_t i = 0; i < count; ++i, bit += bits) {
        const std::uint8_t* p = bytes + (bit >> 3);
        const unsigned shift = static_cast<unsigned>(bit & 7);
        std::uint64_t v = load_le<std::uint64_t>(p) >> shift;
        if (shift) v |= static_cast<std::uint64_t>(p[8]) << (64 - shift);
        raw[i] = v & mask;
    }
}

template <typename T>
void unpack_aligned(const std::uint8_t* p, std::size_t count, std::uint64_t* raw) {
    for (std::size_t i = 0; i < count; ++i) raw[i] = load_le<T>(p + i * sizeof(T));
}

}  // namespace

void unpack_bits(const std::uint8_t* bytes, std::uint64_t bit, unsigned bits, std::size_t count,
                 std::uint64_t* raw) {
    if ((bit & 7) == 0) {
        const std::uint8_t* p = bytes + (bit >> 3);
        switch (bits) {
            case 8:
                return unpack_aligned<std::uint8_t>(p, count, raw);
            case 16:
                return unpack_aligned<std::uint16_t>(p, count, raw);
            case 32:
                return unpack_aligned<std::uint32_t>(p, count, raw);
            case 64:
                return unpack_aligned<std::uint64_t>(p, count, raw);
            default:
                break;
        }
    }
    if (bits <= 56) return unpack_narrow(bytes, bit, bits, count, raw);
    unpack_wide(bytes, bit, bits, count, raw);
}

VectorReader::VectorReader(const PagedFile& file, const ScanHeader& scan, std::string label)
    : file_(file), scan_(scan), label_(std::move(label)) {
    read_section_header();
    streams_.resize(scan.fields.size());
    for (auto& s : streams_) {
        s.next_packet = data_;
        s.bytes.assign(8, 0);
    }
    raw_.resize(kDecodeBlock);
    cache_.reserve(kMaxCachedPackets);
}

void VectorReader::fail(std::uint64_t logical, const std::string& detail) const {
    file_.fail(logical_to_physical(logical), "E57 compressed vector of " + label_ + ": " + detail);
}

void VectorReader::read_section_header() {
    const std::uint64_t physical = scan_.section_physical;
    const std::string where = "E57 compressed vector of " + label_ + ": ";
    if (!is_payload_offset(physical) || physical >= file_.physical_size()) {
        file_.fail(physical, where + "section offset " + std::to_string(physical) +
                                 " lies outside the file's page payloads (file " +
                                 std::to_string(file_.physical_size()) + " bytes)");
    }
    start_ = physical_to_logical(physical);
    std::uint8_t h[kSectionHeader];
    file_.read(start_, h, sizeof h, "compressed vector section header");
    if (h[0] != 1) {
        fail(start_, "section id " + std::to_string(h[0]) +
                         " where 1 (compressed vector) "
                         "is expected");
    }
    const auto length = load_le<std::uint64_t>(h + 8);
    const auto data_physical = load_le<std::uint64_t>(h + 16);
    if (length < kSectionHeader || length > file_.logical_size() - start_) {
        fail(start_ + 8, "section length " + std::to_string(length) + " runs outside the file (" +
                             std::to_string(file_.logical_size()) + " logical bytes)");
    }
    end_ = start_ + length;
    if (scan_.records == 0) {
        data_ = end_;
        return;
    }
    if (!is_payload_offset(data_physical) || physical_to_logical(data_physical) < start_ + 32 ||
        physical_to_logical(data_physical) >= end_) {
        fail(start_ + 16, "first data packet offset " + std::to_string(data_physical) +
                              " lies outside the section");
    }
    data_ = physical_to_logical(data_physical);
    // Every record needs its fields' bits in the section: a larger count is a corrupt header.
    std::uint64_t bits = 0;
    for (const auto& f : scan_.fields) bits += f.bits;
    const std::uint64_t available_bits = (end_ - data_) * 8;
    if (scan_.records > available_bits / std::max<std::uint64_t>(bits, 1)) {
        fail(start_, "recordCount " + std::to_string(scan_.records) + " of " +
                         std::to_string(bits) + " bits each cannot fit in a section of " +
                         std::to_string(length) + " bytes");
    }
}

void VectorReader::load_packet(Packet& p, std::uint64_t logical) {
    p.logical = ~0ull;
    std::uint8_t h[6] = {};
    if (end_ - logical < 4) fail(logical, "packet header runs past the end of the section");
    file_.read(logical, h, 4, "compressed vector packet");
    p.type = h[0];
    p.length = static_cast<std::uint32_t>(load_le<std::uint16_t>(h + 2)) + 1;
    if (p.type > 2) fail(logical, "unknown packet type " + std::to_string(p.type));
    if (p.length > end_ - logical) {
        fail(logical,
             "packet of " + std::to_string(p.length) + " bytes runs past the end of the section");
    }
    p.stream_offset.clear();
    p.stream_length.clear();
    if (p.type != 1) {  // index and empty packets carry no field data
        p.logical = logical;
        return;
    }
    p.bytes.resize(p.length);
    file_.read(logical, p.bytes.data(), p.length, "compressed vector data packet");
    if (p.length < 6) fail(logical, "data packet shorter than its header");
    const std::size_t count = load_le<std::uint16_t>(p.bytes.data() + 4);
    std::size_t offset = 6 + 2 * count;
    if (offset > p.length) {
        fail(logical, "data packet of " + std::to_string(p.length) + " bytes cannot list " +
                          std::to_string(count) + " bytestreams");
    }
    for (std::size_t k = 0; k < count; ++k) {
        const std::uint32_t len = load_le<std::uint16_t>(p.bytes.data() + 6 + 2 * k);
        p.stream_offset.push_back(static_cast<std::uint32_t>(offset));
        p.stream_length.push_back(len);
        offset += len;
    }
    if (offset > p.length) {
        fail(logical, "bytestreams of " + std::to_string(offset) +
                          " bytes overrun the data packet of " + std::to_string(p.length));
    }
    p.logical = logical;
}

const VectorReader::Packet& VectorReader::packet_at(std::uint64_t logical) {
    ++tick_;
    for (auto& p : cache_) {
        if (p.logical == logical) {
            p.used = tick_;
            return p;
        }
    }
    Packet* slot = nullptr;
    if (cache_.size() < std::min(kMaxCachedPackets, streams_.size() + 2)) {
        slot = &cache_.emplace_back();
    } else {
        slot = &*std::min_element(cache_.begin(), cache_.end(),
                                  [](const Packet& a, const Packet& b) { return a.used < b.used; });
    }
    load_packet(*slot, logical);
    slot->used = tick_;
    return *slot;
}

void VectorReader::refill(std::size_t index) {
    Stream& s = streams_[index];
    // Keep the bytes not yet consumed, at the front.
    const std::size_t consumed = static_cast<std::size_t>(s.bit >> 3);
    std::memmove(s.bytes.data(), s.bytes.data() + consumed, s.size - consumed);
    s.size -= consumed;
    s.bit -= std::uint64_t{consumed} * 8;
    while (s.next_packet < end_) {
        const Packet& p = packet_at(s.next_packet);
        s.next_packet += p.length;
        if (p.type != 1 || index >= p.stream_length.size() || p.stream_length[index] == 0) continue;
        const std::uint32_t len = p.stream_length[index];
        s.bytes.resize(s.size + len + 8);
        std::memcpy(s.bytes.data() + s.size, p.bytes.data() + p.stream_offset[index], len);
        s.size += len;
        std::memset(s.bytes.data() + s.size, 0, 8);
        return;
    }
    fail(end_, "the section ends after " + std::to_string(s.values) + " of " +
                   std::to_string(scan_.records) + " values of field " + scan_.fields[index].name);
}

void VectorReader::read(std::size_t index, double* out, std::size_t n) {
    const Field& f = scan_.fields[index];
    Stream& s = streams_[index];
    if (n > scan_.records - s.values) {
        fail(start_, "read past the " + std::to_string(scan_.records) + " records");
    }
    if (f.bits == 0) {  // a constant: no bytes in the stream
        const double v =
            static_cast<double>(f.minimum) * (f.kind == FieldKind::kScaledInteger ? f.scale : 1.0) +
            (f.kind == FieldKind::kScaledInteger ? f.offset : 0.0);
        std::fill(out, out + n, v);
        s.values += n;
        return;
    }
    while (n > 0) {
        const std::uint64_t available = (std::uint64_t{s.size} * 8 - s.bit) / f.bits;
        if (available == 0) {
            refill(index);
            continue;
        }
        const std::size_t m = static_cast<std::size_t>(
            std::min<std::uint64_t>({n, available, std::uint64_t{kDecodeBlock}}));
        const std::uint8_t* bytes = s.bytes.data();
        if (f.kind == FieldKind::kFloat) {
            const std::uint8_t* p = bytes + (s.bit >> 3);  // floats stay byte-aligned
            if (f.single) {
                for (std::size_t i = 0; i < m; ++i) out[i] = load_le<float>(p + 4 * i);
            } else {
                std::memcpy(out, p, m * sizeof(double));
            }
        } else {
            unpack_bits(bytes, s.bit, f.bits, m, raw_.data());
            const auto minimum = static_cast<std::uint64_t>(f.minimum);
            const bool scaled = f.kind == FieldKind::kScaledInteger;
            for (std::size_t i = 0; i < m; ++i) {
                const auto v = static_cast<double>(static_cast<std::int64_t>(minimum + raw_[i]));
                out[i] = scaled ? v * f.scale + f.offset : v;
            }
        }
        s.bit += std::uint64_t{m} * f.bits;
        s.values += m;
        out += m;
        n -= m;
    }
}

}  // namespace floorscan::io::e57
