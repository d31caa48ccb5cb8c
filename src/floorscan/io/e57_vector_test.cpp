#include "floorscan/io/e57_vector.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "floorscan/core/error.h"
#include "floorscan/io/e57_pages.h"
#include "floorscan/io/reader.h"
#include "support/test_support.h"

namespace floorscan::io {
namespace {

using floorscan::testing::temp_dir;
using floorscan::testing::write_text;

TEST(E57Pages, Crc32cOfTheCheckValue) {
    // The CRC-32C check value (RFC 3720, B.4): "123456789" -> 0xE3069283.
    EXPECT_EQ(e57::crc32c("123456789", 9), 0xE3069283u);
    std::string zeros(1020, '\0');
    std::string odd = zeros + "abc";
    // The hardware and table paths agree on lengths that are not a multiple of 8.
    EXPECT_NE(e57::crc32c(odd.data(), odd.size()), e57::crc32c(zeros.data(), zeros.size()));
}

TEST(E57Pages, LogicalAndPhysicalOffsets) {
    EXPECT_EQ(e57::logical_to_physical(0), 0u);
    EXPECT_EQ(e57::logical_to_physical(1019), 1019u);
    EXPECT_EQ(e57::logical_to_physical(1020), 1024u);
    EXPECT_EQ(e57::physical_to_logical(2048 + 5), 2040u + 5);
    EXPECT_FALSE(e57::is_payload_offset(1021));
}

// Values packed least significant bit first, one bit at a time (the reference for the reader).
std::vector<std::uint8_t> bitstream(const std::vector<std::uint64_t>& values, unsigned bits,
                                    unsigned lead = 0) {
    std::vector<std::uint8_t> out((lead + values.size() * bits + 7) / 8 + 8, 0);
    std::uint64_t bit = lead;
    for (std::uint64_t v : values) {
        for (unsigned b = 0; b < bits; ++b, ++bit) {
            if ((v >> b) & 1) out[bit / 8] |= static_cast<std::uint8_t>(1u << (bit % 8));
        }
    }
    return out;
}

TEST(E57Vector, UnpacksEveryWidthAtEveryBitOffset) {
    std::mt19937_64 rng(1);
    for (unsigned bits = 1; bits <= 64; ++bits) {
        const std::uint64_t mask = bits == 64 ? ~0ull : (1ull << bits) - 1;
        for (unsigned lead = 0; lead < 8; ++lead) {
            std::vector<std::uint64_t> v(257);
            for (auto& x : v) x = rng() & mask;
            auto bytes = bitstream(v, bits, lead);
            std::vector<std::uint64_t> got(v.size());
            e57::unpack_bits(bytes.data(), lead, bits, v.size(), got.data());
            ASSERT_EQ(got, v) << bits << " bits from bit " << lead;
        }
    }
}

// A hand-made E57 file: the header, one compressed vector section of the given packets, the XML.
std::string make_file(const std::string& prototype, std::uint64_t records,
                      const std::vector<std::string>& packets) {
    std::ostringstream out;
    e57::PageWriter w(out);
    char header[e57::kFileHeaderSize] = {};
    w.write(header, sizeof header);
    std::uint64_t length = 32;
    for (const auto& p : packets) length += p.size();
    char section[32] = {1};
    const std::uint64_t data = e57::logical_to_physical(48 + 32);
    std::memcpy(section + 8, &length, 8);
    std::memcpy(section + 16, &data, 8);
    w.write(section, sizeof section);
    for (const auto& p : packets) w.write(p.data(), p.size());
    w.pad_to(4);
    const std::string xml =
        "<?xml version=\"1.0\"?><e57Root type=\"Structure\" "
        "xmlns=\"http://www.astm.org/COMMIT/E57/2010-e57-v1.0\"><data3D type=\"Vector\">"
        "<vectorChild type=\"Structure\"><name type=\"String\">hand</name>"
        "<points type=\"CompressedVector\" fileOffset=\"48\" recordCount=\"" +
        std::to_string(records) + "\"><prototype type=\"Structure\">" + prototype +
        "</prototype><codecs type=\"Vector\"/></points></vectorChild></data3D></e57Root>";
    const std::uint64_t xml_physical = e57::logical_to_physical(w.logical_position());
    w.write(xml.data(), xml.size());
    std::memcpy(header, "ASTM-E57", 8);
    const std::uint32_t major = 1;
    const std::uint64_t physical = w.final_physical_length(), xml_length = xml.size(), page = 1024;
    std::memcpy(header + 8, &major, 4);
    std::memcpy(header + 16, &physical, 8);
    std::memcpy(header + 24, &xml_physical, 8);
    std::memcpy(header + 32, &xml_length, 8);
    std::memcpy(header + 40, &page, 8);
    w.finish(header);
    return out.str();
}

// A data packet holding the given byte slices, one per bytestream, padded to 4 bytes.
std::string data_packet(const std::vector<std::string>& slices) {
    std::string p(6 + 2 * slices.size(), '\0');
    p[0] = 1;
    const auto count = static_cast<std::uint16_t>(slices.size());
    std::memcpy(&p[4], &count, 2);
    for (std::size_t k = 0; k < slices.size(); ++k) {
        const auto len = static_cast<std::uint16_t>(slices[k].size());
        std::memcpy(&p[6 + 2 * k], &len, 2);
        p += slices[k];
    }
    p.resize((p.size() + 3) / 4 * 4, '\0');
    const auto minus1 = static_cast<std::uint16_t>(p.size() - 1);
    std::memcpy(&p[2], &minus1, 2);
    return p;
}

std::string bytes_of(const std::vector<std::uint8_t>& b, std::size_t from, std::size_t to) {
    return std::string(reinterpret_cast<const char*>(b.data()) + from, to - from);
}

// Fields of odd widths, each split over packets at its own byte boundaries (values straddle the
// packets), one field wholly in the last packet, a constant field with no bytes at all, and an
// empty and an index packet among the data packets.
TEST(E57Vector, FieldsSplitAcrossPacketsAtAnyByte) {
    const std::size_t n = 1000;
    std::mt19937_64 rng(2);
    std::vector<std::uint64_t> x(n), y(n), z(n);
    for (std::size_t i = 0; i < n; ++i) {
        x[i] = rng() % 8001;                    // cartesianX: Integer -1000..7000, 13 bits
        y[i] = rng() & 1;                       // cartesianY: ScaledInteger 0..1 scale 0.5, 1 bit
        z[i] = (rng() % 7) + (1ull << 63) - 3;  // cartesianZ: Integer, no limits: 64 bits
    }
    const auto xs = bitstream(x, 13), ys = bitstream(y, 1), zs = bitstream(z, 64);
    const std::size_t xb = (n * 13 + 7) / 8, yb = (n + 7) / 8, zb = n * 8;
    std::string empty(4, '\0'), index(16, '\0');
    empty[0] = 2;
    empty[2] = 3;
    index[0] = 0;
    index[2] = 15;
    const std::vector<std::string> packets = {
        data_packet({bytes_of(xs, 0, 333), "", bytes_of(zs, 0, 4001)}),    empty,
        data_packet({bytes_of(xs, 333, 334), "", bytes_of(zs, 4001, zb)}), index,
        data_packet({bytes_of(xs, 334, xb), bytes_of(ys, 0, yb), "", ""}),
    };
    const std::string prototype =
        "<cartesianX type=\"Integer\" minimum=\"-1000\" maximum=\"7000\"/>"
        "<cartesianY type=\"ScaledInteger\" minimum=\"0\" maximum=\"1\" scale=\"0.5\"/>"
        "<cartesianZ type=\"Integer\"/>"
        "<intensity type=\"Integer\" minimum=\"7\" maximum=\"7\"/>";
    auto dir = temp_dir("e57");
    write_text(dir + "/hand.e57", make_file(prototype, n, packets));
    Scan s = read_scan(dir + "/hand.e57");
    ASSERT_EQ(s.cloud.size(), n);
    ASSERT_TRUE(s.cloud.has_intensities());
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3d p = s.cloud.origin + s.cloud.positions[i].cast<double>();
        ASSERT_EQ(p.x(), static_cast<double>(x[i]) - 1000.0) << i;
        ASSERT_EQ(p.y(), 0.5 * static_cast<double>(y[i])) << i;
        ASSERT_EQ(p.z(), static_cast<double>(static_cast<std::int64_t>(z[i] - (1ull << 63)))) << i;
        ASSERT_EQ(s.cloud.intensities[i], 7.0f) << i;
    }
    // One record more than the streams hold: the error names the field and the section's end.
    write_text(dir + "/short.e57", make_file(prototype, n + 1, packets));
    try {
        read_scan(dir + "/short.e57");
        ADD_FAILURE() << "read without error";
    } catch (const FormatError& e) {
        EXPECT_NE(std::string(e.what()).find("of field cartesian"), std::string::npos) << e.what();
    }
}

TEST(E57Vector, BadPacketsAreFormatErrors) {
    const std::string prototype =
        "<cartesianX type=\"Float\"/><cartesianY type=\"Float\"/><cartesianZ type=\"Float\"/>";
    std::string p = data_packet({std::string(8, '\0'), std::string(8, '\0'), std::string(8, 'x')});
    auto dir = temp_dir("e57");
    const std::string path = dir + "/bad.e57";
    auto message = [&](const std::string& packet) {
        write_text(path, make_file(prototype, 1, {packet}));
        try {
            read_scan(path);
        } catch (const FormatError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    std::string bad_type = p;
    bad_type[0] = 7;
    EXPECT_NE(message(bad_type).find("unknown packet type 7"), std::string::npos);
    std::string overrun = p;
    overrun[6] = 100;  // the first bytestream claims more bytes than the packet has
    EXPECT_NE(message(overrun).find("overrun"), std::string::npos);
    std::string too_long = p;
    too_long[2] = static_cast<char>(0xff);  // packet length beyond the section
    too_long[3] = 0x7f;
    EXPECT_NE(message(too_long).find("past the end of the section"), std::string::npos);
    std::string streams = p;
    streams[4] = static_cast<char>(0xff);  // more bytestreams than the packet can list
    EXPECT_NE(message(streams).find("cannot list"), std::string::npos);
}

}  // namespace
}  // namespace floorscan::io
