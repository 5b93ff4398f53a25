// A small JSON reader for the tests, strict enough to reject unbalanced or
// malformed text, and checks of the GeoJSON the writers produce.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "peel/types.hpp"

namespace peel::testing {

struct JsonMember;

// One JSON value: its type and, as the type says, its number, text, items or members.
struct Json {
    enum class Type { null, boolean, number, string, array, object } type = Type::null;
    double number = 0.0;  // also a boolean: 1 or 0
    std::string text;
    std::vector<Json> items;
    std::vector<JsonMember> members;  // in their order

    // The member named key; fails the test when absent.
    const Json& operator[](const std::string& key) const;
    // Whether a member is named key.
    bool has(const std::string& key) const;
};

// One member of an object (a struct of its own: a std::pair of a Json inside
// Json does not compile with clang and libstdc++).
struct JsonMember {
    std::string key;
    Json value;
};

// Parses the whole text as one JSON value (strings without escapes); throws
// std::runtime_error naming the offset on malformed input.
Json parse_json(std::string_view text);

// A GeoJSON position as a point (exactly two numbers); fails the test otherwise.
Point position(const Json& j);

// Twice the signed area of a closed GeoJSON ring (last position repeats the first).
double ring_area2(const Json& ring);

// Checks that a ring is closed and lists exactly the given points, closed.
void check_ring(const Json& ring, const std::vector<Point>& points, const std::vector<PointId>& ids);

}  // namespace peel::testing
