// A small JSON reader and GeoJSON checks for the tests (see json_check.hpp).
#include "json_check.hpp"

#include <catch2/catch.hpp>

#include <cctype>
#include <cstdlib>
#include <stdexcept>
#include <utility>

namespace peel::testing {
namespace {

// Recursive-descent JSON parser; throws std::runtime_error on malformed input.
class JsonParser {
public:
    // A parser over the text s.
    explicit JsonParser(std::string_view s) : s_(s) {}
    // Parses the whole text as one value.
    Json parse() {
        Json v = value();
        skip_space();
        if (i_ != s_.size()) fail("trailing characters");
        return v;
    }

private:
    // Throws the error, with the offset it is at.
    [[noreturn]] void fail(const std::string& why) {
        throw std::runtime_error("JSON: " + why + " at offset " + std::to_string(i_));
    }
    // Steps over blanks.
    void skip_space() {
        while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    // The next character after blanks; fails at the end.
    char peek() {
        skip_space();
        if (i_ >= s_.size()) fail("unexpected end");
        return s_[i_];
    }
    // Consumes c (after blanks); fails on any other character.
    void expect(char c) {
        if (peek() != c) fail(std::string("expected ") + c);
        ++i_;
    }
    // Steps over the literal w when it comes next.
    bool word(std::string_view w) {
        if (s_.substr(i_, w.size()) != w) return false;
        i_ += w.size();
        return true;
    }
    // One value of any type.
    Json value() {
        const char c = peek();
        if (c == '{') return object();
        if (c == '[') return array();
        if (c == '"') return Json{Json::Type::string, 0.0, string(), {}, {}};
        if (word("null")) return Json{};
        if (word("true")) return Json{Json::Type::boolean, 1.0, {}, {}, {}};
        if (word("false")) return Json{Json::Type::boolean, 0.0, {}, {}, {}};
        return number();
    }
    // An object: members in their order.
    Json object() {
        Json v{Json::Type::object, 0.0, {}, {}, {}};
        expect('{');
        if (peek() == '}') {
            ++i_;
            return v;
        }
        do {
            if (peek() != '"') fail("expected key");
            std::string key = string();
            expect(':');
            v.members.push_back(JsonMember{std::move(key), value()});
        } while (peek() == ',' && ++i_);
        expect('}');
        return v;
    }
    // An array.
    Json array() {
        Json v{Json::Type::array, 0.0, {}, {}, {}};
        expect('[');
        if (peek() == ']') {
            ++i_;
            return v;
        }
        do v.items.push_back(value());
        while (peek() == ',' && ++i_);
        expect(']');
        return v;
    }
    // A string without escapes.
    std::string string() {
        expect('"');
        const std::size_t end = s_.find('"', i_);
        if (end == std::string_view::npos) fail("unterminated string");
        std::string out(s_.substr(i_, end - i_));
        if (out.find('\\') != std::string::npos) fail("escapes are not expected");
        i_ = end + 1;
        return out;
    }
    // A number in JSON's grammar (no inf, no nan).
    Json number() {
        const std::size_t start = i_;
        auto digits = [&] {
            const std::size_t from = i_;
            while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
            if (i_ == from) fail("expected digits");
        };
        if (s_[i_] == '-') ++i_;
        digits();
        if (i_ < s_.size() && s_[i_] == '.') {
            ++i_;
            digits();
        }
        if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
            ++i_;
            if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
            digits();
        }
        const std::string token(s_.substr(start, i_ - start));
        return Json{Json::Type::number, std::strtod(token.c_str(), nullptr), {}, {}, {}};
    }
    std::string_view s_;
    std::size_t i_ = 0;
};

}  // namespace

// Looks the key up among the members in order.
const Json& Json::operator[](const std::string& key) const {
    for (const auto& [k, v] : members)
        if (k == key) return v;
    FAIL("missing JSON key " << key);
    return *this;
}

// Looks the key up among the members.
bool Json::has(const std::string& key) const {
    for (const auto& m : members)
        if (m.key == key) return true;
    return false;
}

// Runs the recursive-descent parser over the whole text.
Json parse_json(std::string_view text) { return JsonParser(text).parse(); }

// A GeoJSON position as a point (exactly two numbers).
Point position(const Json& j) {
    REQUIRE(j.type == Json::Type::array);
    REQUIRE(j.items.size() == 2);
    return {j.items[0].number, j.items[1].number};
}

// Twice the signed area of a closed GeoJSON ring (last position repeats the first).
double ring_area2(const Json& ring) {
    double a = 0.0;
    for (std::size_t i = 0; i + 1 < ring.items.size(); ++i) {
        const Point p = position(ring.items[i]);
        const Point q = position(ring.items[i + 1]);
        a += p.x * q.y - q.x * p.y;
    }
    return a;
}

// Checks that a ring is closed and lists exactly the given points, closed.
void check_ring(const Json& ring, const std::vector<Point>& points, const std::vector<PointId>& ids) {
    REQUIRE(ring.items.size() == ids.size() + 1);
    for (std::size_t i = 0; i <= ids.size(); ++i) CHECK(position(ring.items[i]) == points[ids[i % ids.size()]]);
}

}  // namespace peel::testing
