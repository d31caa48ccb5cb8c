#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>

// Number parsing for the text readers (XYZ/CSV/PTS, OBJ): a fast exact path for plain decimals
// and std::from_chars for everything else (exponents, long mantissas, nan, inf).
namespace floorscan::io::detail {

inline bool is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// Parses a number at [p, end). Returns the first byte after it, or nullptr when there is none.
// A decimal with at most 19 digits whose mantissa is below 2^53 and at most 22 fraction digits
// is m / 10^k with both operands exact, so IEEE division rounds it correctly, like from_chars.
inline const char* parse_number(const char* p, const char* end, double& out) {
    static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                        1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                        1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const char* start = p;
    bool negative = false;
    if (p < end && (*p == '-' || *p == '+')) {
        negative = *p == '-';
        ++p;
    }
    std::uint64_t m = 0;
    int digits = 0, fraction = 0;
    bool fast = true;
    const char* q = p;
    while (q < end && static_cast<unsigned>(*q - '0') < 10) {
        if (digits < 19) {
            m = m * 10 + static_cast<unsigned>(*q - '0');
            if (m) ++digits;
        } else {
            fast = false;
        }
        ++q;
    }
    bool any = q > p;
    if (q < end && *q == '.') {
        ++q;
        const char* f = q;
        while (q < end && static_cast<unsigned>(*q - '0') < 10) {
            if (digits < 19 && fraction < 22) {
                m = m * 10 + static_cast<unsigned>(*q - '0');
                if (m) ++digits;
                ++fraction;
            } else {
                fast = false;
            }
            ++q;
        }
        any = any || q > f;
    }
    if (any && fast && (q == end || (*q != 'e' && *q != 'E')) && m < (1ull << 53)) {
        double v = static_cast<double>(m) / kPow10[fraction];
        out = negative ? -v : v;
        return q;
    }
    // from_chars accepts no leading '+'.
    const char* s = (start < end && *start == '+') ? start + 1 : start;
    auto r = std::from_chars(s, end, out);
    if (r.ec == std::errc::result_out_of_range) {
        out = (s < end && *s == '-') ? -HUGE_VAL : HUGE_VAL;
        // Skip the rest of the number so the caller sees where it ends.
        const char* e = s;
        while (e < end && !is_blank(*e) && *e != ',' && *e != ';' && *e != '\n') ++e;
        return e;
    }
    if (r.ec != std::errc()) return nullptr;
    return r.ptr;
}

}  // namespace floorscan::io::detail
