// Tests of the tests' own JSON and XML checkers (json_check, xml_check): they
// accept what a writer may produce and reject broken text, so a writer test
// that passes through them cannot pass on malformed output.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "json_check.hpp"
#include "xml_check.hpp"

using peel::Point;
using peel::testing::Json;
using peel::testing::numbers_in;
using peel::testing::parse_json;
using peel::testing::parse_xml;
using peel::testing::pixel_points;
using peel::testing::position;
using peel::testing::ring_area2;
using peel::testing::XmlDoc;

TEST_CASE("the JSON checker itself rejects broken text", "[checkers][json]") {
    CHECK_THROWS_AS(parse_json("{\"a\":[1,2}"), std::runtime_error);
    CHECK_THROWS(parse_json("{\"a\":1"));
    CHECK_THROWS(parse_json("[1,2]]"));
    CHECK_THROWS(parse_json("[inf]"));
    CHECK_THROWS(parse_json("[nan]"));
    CHECK_THROWS(parse_json("[1.]"));
    CHECK_THROWS(parse_json("{\"a\" 1}"));
    CHECK_THROWS(parse_json("\"unterminated"));
    CHECK_THROWS(parse_json("\"a\\\"b\""));  // escapes are never written, so never accepted
    CHECK_THROWS(parse_json(""));
    CHECK_NOTHROW(parse_json("{\"a\":[1e+300,-0.5,null]}"));
}

TEST_CASE("the JSON checker reads every value type, members in their order", "[checkers][json]") {
    const Json doc = parse_json(
        " {\"n\": -2.5e1, \"t\": true, \"f\": false, \"z\": null, \"s\": \"x y\",\n"
        "  \"a\": [], \"o\": {}, \"m\": [[1, 2], {\"k\": 3}]} ");
    REQUIRE(doc.type == Json::Type::object);
    REQUIRE(doc.members.size() == 8);
    CHECK(doc.members[0].key == "n");
    CHECK(doc.members[7].key == "m");
    CHECK(doc["n"].number == -25.0);
    CHECK(doc["t"].type == Json::Type::boolean);
    CHECK(doc["t"].number == 1.0);
    CHECK(doc["f"].number == 0.0);
    CHECK(doc["z"].type == Json::Type::null);
    CHECK(doc["s"].text == "x y");
    CHECK(doc["a"].type == Json::Type::array);
    CHECK(doc["a"].items.empty());
    CHECK(doc["o"].members.empty());
    CHECK(doc["m"].items[1]["k"].number == 3.0);
    CHECK(doc.has("s"));
    CHECK_FALSE(doc.has("missing"));
}

TEST_CASE("the GeoJSON helpers read positions and ring areas", "[checkers][json]") {
    const Json ring = parse_json("[[0, 0], [4, 0], [4, 2], [0, 2], [0, 0]]");
    CHECK(position(ring.items[2]) == Point{4, 2});
    CHECK(ring_area2(ring) == 16.0);
    CHECK(ring_area2(parse_json("[[0, 0], [0, 2], [4, 2], [4, 0], [0, 0]]")) == -16.0);
}

TEST_CASE("the XML checker itself rejects broken text", "[checkers][xml]") {
    CHECK_THROWS_AS(parse_xml("<svg><g></svg>"), std::runtime_error);
    CHECK_THROWS(parse_xml("<svg a=1/>"));
    CHECK_THROWS(parse_xml("<svg/><svg/>"));
    CHECK_THROWS(parse_xml("<svg a=\"1\" a=\"2\"/>"));
    CHECK_THROWS(parse_xml("<svg a=\"1/>"));
    CHECK_THROWS(parse_xml("<svg>"));
    CHECK_THROWS(parse_xml("text<svg/>"));
    CHECK_THROWS(parse_xml("<svg>a & b</svg>"));
    CHECK_THROWS(parse_xml("<svg"));
    CHECK_NOTHROW(parse_xml("<?xml version=\"1.0\"?>\n<svg><g x=\"1\"/></svg>\n"));
}

TEST_CASE("the XML checker lists elements in order, with attributes, counts and text", "[checkers][xml]") {
    const XmlDoc doc = parse_xml(
        "<svg width=\"10\"><g>\n<polygon points=\"1,2 3.5,-4\"/>caption</g>"
        "<polygon points=\"0,0\"/></svg>");
    REQUIRE(doc.elements.size() == 4);
    CHECK(doc.elements[0].name == "svg");
    CHECK(doc.elements[0].attrs.at("width") == "10");
    CHECK(doc.elements[2].name == "polygon");
    CHECK(doc.counts.at("polygon") == 2);
    CHECK(doc.texts.find("caption") != std::string::npos);
    CHECK(pixel_points(doc, "polygon") == std::vector<Point>{{1, 2}, {3.5, -4}});
    CHECK(numbers_in("M 1 2 L -3.25,4e2") == std::vector<double>{1, 2, -3.25, 400});
}
