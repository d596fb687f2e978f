#include "mc/scene_file.h"
#include "mclab_catch.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

using namespace mc;
using Catch::Contains;
using Catch::StartsWith;
using Json = nlohmann::json;

namespace {

/// A small valid scene: every key of every block, so each test changes one thing.
Json validScene() {
    return Json::parse(R"({
        "name": "unit",
        "description": "one of each shape",
        "camera": {"eye": [0, 1, 5], "look_at": [0, 0.5, 0], "up": [0, 1, 0], "fov": 45,
                   "width": 64, "height": 48},
        "render": {"spp": 4, "seed": 7, "threads": 2, "exposure": -1, "max_depth": 3},
        "materials": {"white": {"diffuse": [0.7, 0.7, 0.7]},
                      "glossy": {"diffuse": [0.2, 0.3, 0.4], "specular": [0.5, 0.5, 0.5],
                                 "exponent": 100}},
        "shapes": [
            {"type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "white"},
            {"type": "triangle", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "material": "glossy"},
            {"type": "quad", "corner": [-5, 0, -5], "edge1": [0, 0, 10], "edge2": [10, 0, 0],
             "material": "white"},
            {"type": "disc", "center": [2, 1, 0], "normal": [0, 0, 2], "radius": 0.5,
             "material": "white"}
        ],
        "lights": [
            {"type": "quad", "corner": [-1, 4, -1], "edge1": [2, 0, 0], "edge2": [0, 0, 2],
             "radiance": [10, 10, 10]},
            {"type": "disc", "center": [0, 5, 0], "normal": [0, -1, 0], "radius": 1,
             "radiance": [1, 2, 3]},
            {"type": "triangle", "vertices": [[0, 3, 0], [0, 3, 1], [1, 3, 0]], "radiance": [1, 1, 1]},
            {"type": "sphere", "center": [3, 3, 3], "radius": 0.25, "radiance": [5, 5, 5]}
        ]
    })");
}

/// The message of the SceneError that parsing `text` throws (fails the test if none is thrown).
std::string errorOf(const std::string& text, const std::string& file = "test.json") {
    try {
        parseScene(text, file);
    } catch (const SceneError& e) {
        return e.what();
    }
    FAIL("no SceneError for:\n" << text);
    return "";
}

/// The error of the valid scene after `change`.
std::string errorAfter(const std::function<void(Json&)>& change) {
    Json j = validScene();
    change(j);
    return errorOf(j.dump());
}

std::filesystem::path tempFile(const std::string& name, const std::string& content) {
    auto path = std::filesystem::temp_directory_path() / ("mclab_test_scene_file_" + name);
    std::ofstream(path, std::ios::binary) << content;
    return path;
}

} // namespace

TEST_CASE("Scene file: a valid scene fills every field", "[scene_file]") {
    Scene s = parseScene(validScene().dump(), "dir/unit_scene.json");
    CHECK(s.name == "unit");
    CHECK(s.camera.eye() == Vec3(0, 1, 5));
    CHECK(s.camera.lookAt() == Vec3(0, 0.5, 0));
    CHECK(s.camera.fovY() == 45.0);
    CHECK(s.camera.width() == 64);
    CHECK(s.camera.height() == 48);
    CHECK(s.render.samplesPerPixel == 4);
    CHECK(s.render.seed == 7);
    CHECK(s.render.threads == 2);
    CHECK(s.render.exposure == -1.0);
    CHECK(s.render.maxDepth == 3);

    REQUIRE(s.materials.size() == 2);
    const Material& glossy = s.materials[std::size_t(s.primitives[1].material)];
    CHECK(glossy.name == "glossy");
    CHECK(glossy.diffuse == Vec3(0.2, 0.3, 0.4));
    CHECK(glossy.specular == Vec3(0.5));
    CHECK(glossy.exponent == 100.0);
    CHECK(s.materials[std::size_t(s.primitives[0].material)].name == "white");

    CHECK(s.spheres.size() == 2);
    CHECK(s.triangles.size() == 2);
    CHECK(s.quads.size() == 2);
    CHECK(s.discs.size() == 2);
    CHECK(s.primitives.size() == 8);
    CHECK(s.discs[0].normal == Vec3(0, 0, 1)); // [0, 0, 2] normalised
    CHECK(s.discs[0].radius == 0.5);

    REQUIRE(s.lights.size() == 4);
    CHECK(s.lights[0].shape == ShapeKind::Quad);
    CHECK(s.lights[1].shape == ShapeKind::Disc);
    CHECK(s.lights[2].shape == ShapeKind::Triangle);
    CHECK(s.lights[3].shape == ShapeKind::Sphere);
    CHECK(s.lights[1].radiance == Vec3(1, 2, 3));
    for (const Light& light : s.lights) {
        CHECK(s.primitives[light.primitive].material == kNone);
        CHECK(s.lightOf(light.primitive) == &light);
    }
    CHECK(s.lightOf(0) == nullptr);
}

TEST_CASE("Scene file: optional blocks take the defaults of camera.h and scene.h", "[scene_file]") {
    Json j = validScene();
    j.erase("camera");
    j.erase("render");
    j.erase("name");
    j.erase("description");
    j["materials"]["white"] = Json::object(); // all material keys optional too
    Scene s = parseScene(j.dump(), "some/dir/my_scene.json");
    const Camera defaultCamera;
    const RenderSettings defaultRender;
    const Material defaultMaterial;
    CHECK(s.name == "my_scene");
    CHECK(s.camera.eye() == defaultCamera.eye());
    CHECK(s.camera.width() == defaultCamera.width());
    CHECK(s.camera.fovY() == defaultCamera.fovY());
    CHECK(s.render.samplesPerPixel == defaultRender.samplesPerPixel);
    CHECK(s.render.seed == defaultRender.seed);
    CHECK(s.render.maxDepth == defaultRender.maxDepth);
    CHECK(defaultRender.maxDepth == 5);
    CHECK(s.materials[std::size_t(s.primitives[0].material)].diffuse == defaultMaterial.diffuse);

    // "up" is optional inside a camera block; eye and look_at are not.
    j = validScene();
    j["camera"].erase("up");
    CHECK(parseScene(j.dump(), "t.json").camera.up() == defaultCamera.up());
    CHECK_THAT(errorAfter([](Json& k) { k["camera"].erase("eye"); }),
               Contains("test.json: /camera: missing key 'eye'; the camera needs 'eye'"));
    // Shapes may be absent (a scene of lights only); a seed may use all 64 bits.
    j = validScene();
    j.erase("shapes");
    j["render"]["seed"] = 18446744073709551615ull;
    Scene lightsOnly = parseScene(j.dump(), "t.json");
    CHECK(lightsOnly.primitives.size() == 4);
    CHECK(lightsOnly.render.seed == 18446744073709551615ull);
}

TEST_CASE("Scene file: syntax errors give line, column, an excerpt with a caret and a fix",
          "[scene_file]") {
    // Trailing comma on line 3: the error is at the '}' after it, column 13.
    std::string msg = errorOf("{\n  \"lights\": [\n    {\"a\": 1,}\n  ]\n}\n", "broken.json");
    CHECK_THAT(msg, StartsWith("broken.json:3:13: syntax error"));
    CHECK_THAT(msg, Contains("remove the comma before '}'"));
    CHECK_THAT(msg, Contains("\n        {\"a\": 1,}\n" + std::string(4 + 12, ' ') + "^"));

    CHECK_THAT(errorOf("// a comment\n{}"), StartsWith("test.json:1:1:"));
    CHECK_THAT(errorOf("// a comment\n{}"), Contains("JSON has no comments"));
    CHECK_THAT(errorOf("{'shapes': []}"), Contains("double quotes"));
    CHECK_THAT(errorOf("{\"fov\": NaN}"), Contains("JSON has no NaN or Infinity"));
    CHECK_THAT(errorOf("{\"fov\": nan}"), Contains("JSON has no NaN or Infinity"));
    CHECK_THAT(errorOf("{\"fov\": Infinity}"), Contains("JSON has no NaN or Infinity"));
    CHECK_THAT(errorOf("{\"fov\": 40 \"spp\": 2}"), Contains("is a ',' missing before this?"));
    CHECK_THAT(errorOf("{\"fov\" 40}"), Contains("a key needs a ':'"));
    // An unexpected string or number is pointed at by its first character.
    CHECK_THAT(errorOf("{\"fov\": 40 \"s\\\"p\"}"), StartsWith("test.json:1:12:"));
    CHECK_THAT(errorOf("{\"eye\": [1 -2.5e3]}"), StartsWith("test.json:1:12:"));
    CHECK_THAT(errorOf("{\"a\": \"no end\n}"), Contains("a string must end with '\"' on the line"));
    CHECK_THAT(errorOf("{\"a\": 1}}"), Contains("text after the closing '}'"));

    // An unclosed bracket points just past the last character, not at a blank line after it.
    msg = errorOf("{\n  \"shapes\": [1, 2\n\n\n");
    CHECK_THAT(msg, StartsWith("test.json:2:18: syntax error while parsing array - unexpected "
                               "end of input; expected ']'"));
    CHECK_THAT(msg, Contains("ends before every '{' and '[' is closed"));

    // The column counts code points, so the caret sits under the error after non-ASCII text.
    msg = errorOf("{\"description\": \"Ω ü\", x}");
    CHECK_THAT(msg, StartsWith("test.json:1:24:"));
    CHECK_THAT(msg,
               Contains("\n    {\"description\": \"Ω ü\", x}\n" + std::string(4 + 23, ' ') + "^"));

    // A long one-line file shows a window of the line around the error, caret aligned.
    std::string longLine = "{\"description\": \"" + std::string(300, 'a') + "\", x}";
    msg = errorOf(longLine);
    CHECK_THAT(msg, StartsWith("test.json:1:321:"));
    std::size_t excerpt = msg.find("\n    ...");
    REQUIRE(excerpt != std::string::npos);
    std::size_t caretLine = msg.find('\n', excerpt + 1);
    std::string shown = msg.substr(excerpt + 1, caretLine - excerpt - 1);
    std::string caret = msg.substr(caretLine + 1);
    REQUIRE(caret.size() <= shown.size());
    CHECK(caret.back() == '^');
    CHECK(shown[caret.size() - 1] == 'x');
    CHECK(shown.size() < 120);
}

TEST_CASE("Scene file: syntax error positions match nlohmann's own line and column",
          "[scene_file]") {
    // nlohmann reports line/column for ASCII text itself; ours, from the byte offset, must agree.
    const char* broken[] = {"{\n\"a\": [1,\n2,,3]}", "{\"a\":\n\n   tru}", "[\n1\n2]",
                            "{\"a\": \"x\ny\"}",     "{\n  \"b\": -}\n",   "{\"a\": 1.}"};
    for (const char* text : broken) {
        std::string expected;
        try {
            Json parsed = Json::parse(text);
            (void)parsed;
        } catch (const Json::parse_error& e) {
            std::string what = e.what();
            std::size_t at = what.find("at line ") + 8;
            std::size_t comma = what.find(", column ", at);
            std::size_t colon = what.find(':', comma);
            std::string line = what.substr(at, comma - at);
            std::string column = what.substr(comma + 9, colon - comma - 9);
            if (column == "0") continue; // nlohmann's column 0: at a newline, which we put at 1
            expected = "test.json:" + line + ":" + column + ":";
        }
        REQUIRE(!expected.empty());
        CHECK_THAT(errorOf(text), StartsWith(expected));
    }
}

TEST_CASE("Scene file: a number overflowing to infinity is a syntax error at its place",
          "[scene_file]") {
    std::string msg = errorOf("{\n  \"camera\": {\"eye\": [0, 1e999, 5]}}");
    CHECK_THAT(msg, StartsWith("test.json:2:25: number 1e999 overflows a double"));
    CHECK_THAT(msg, Contains("expected a finite number"));
    // Underflow is harmless (it reads as 0), and then caught as the zero radius it is.
    CHECK_THAT(errorAfter([](Json& j) { j["shapes"][0]["radius"] = 0.0; }),
               Contains("/shapes/0/radius: got 0; expected a radius > 0"));
    // (the first "radius":1 of the compact dump is the disc light's: keys are sorted)
    std::string text = validScene().dump();
    std::size_t radius = text.find("\"radius\":1,");
    REQUIRE(radius != std::string::npos);
    text.replace(radius, 11, "\"radius\":1e-999,");
    CHECK_THAT(errorOf(text), Contains("/lights/1/radius: got 0; expected a radius > 0"));
    // Finite but absurd magnitudes are refused before their products overflow.
    CHECK_THAT(errorAfter([](Json& j) { j["shapes"][0]["center"][2] = 1e300; }),
               Contains("test.json: /shapes/0/center/2: got 1e+300, which is out of range; "
                        "expected a magnitude of at most 1e+12"));
}

TEST_CASE("Scene file: values of the wrong type name their path and the expected type",
          "[scene_file]") {
    CHECK(errorAfter([](Json& j) { j["shapes"][0]["radius"] = "1"; }) ==
          "test.json: /shapes/0/radius: got the string \"1\"; expected a number");
    CHECK(errorAfter([](Json& j) {
              j["camera"]["eye"] = {0, 1};
          }) ==
          "test.json: /camera/eye: got an array of 2 elements; expected an array of 3 numbers "
          "[x, y, z]");
    CHECK(errorAfter([](Json& j) { j["lights"][0]["radiance"][1] = "bright"; }) ==
          "test.json: /lights/0/radiance/1: got the string \"bright\"; expected a number");
    CHECK_THAT(errorAfter([](Json& j) { j["materials"]["white"]["diffuse"] = 0.7; }),
               Contains("/materials/white/diffuse: got the number 0.7; expected an array of 3 "
                        "numbers [r, g, b]"));
    CHECK_THAT(errorAfter([](Json& j) { j["shapes"][1]["vertices"].erase(2); }),
               Contains("/shapes/1/vertices: got an array of 2 elements; expected 3 points"));
    CHECK_THAT(errorAfter([](Json& j) { j["shapes"] = Json::object(); }),
               Contains("test.json: /shapes: got an object; expected an array of shapes"));
    CHECK_THAT(errorAfter([](Json& j) { j["shapes"][2] = 3; }),
               Contains("/shapes/2: got the number 3; expected an object {...} for a shape"));
    CHECK_THAT(errorAfter([](Json& j) { j["shapes"][0]["material"] = 1; }),
               Contains("/shapes/0/material: got the number 1; expected a string"));
    CHECK_THAT(errorAfter([](Json& j) { j["camera"]["width"] = 64.5; }),
               Contains("/camera/width: got 64.5, not a whole number; expected a whole number in "
                        "[1, 16384]"));
    CHECK(parseScene(
              [] {
                  Json j = validScene();
                  j["camera"]["width"] = 64.0; // a whole float is fine
                  return j.dump();
              }(),
              "t.json")
              .camera.width() == 64);
    CHECK_THAT(errorAfter([](Json& j) { j["render"]["seed"] = -1; }),
               Contains("/render/seed: got -1; expected a whole number ≥ 0"));
    CHECK_THAT(errorAfter([](Json& j) { j["name"] = 5; }),
               Contains("test.json: /name: got the number 5; expected a string"));
    CHECK_THAT(errorAfter([](Json& j) { j["materials"] = Json::array(); }),
               Contains("/materials: got an empty array; expected an object of named materials"));
}

TEST_CASE("Scene file: unknown keys are errors, with the nearest known key suggested",
          "[scene_file]") {
    CHECK(errorAfter([](Json& j) {
              j["shapes"][0].erase("radius");
              j["shapes"][0]["radus"] = 1;
          }) == "test.json: /shapes/0/radus: unknown key 'radus'; did you mean 'radius'?");
    CHECK_THAT(errorAfter([](Json& j) {
                   j["camera"].erase("look_at");
                   j["camera"]["looks_at"] = {0, 0, 0};
               }),
               Contains("test.json: /camera/looks_at: unknown key 'looks_at'; did you mean "
                        "'look_at'?"));
    // A misspelt optional key is caught too: it would otherwise silently keep the default.
    CHECK(errorAfter([](Json& j) { j["camera"]["fvo"] = 30; }) ==
          "test.json: /camera/fvo: unknown key 'fvo'; did you mean 'fov'? (the camera takes "
          "'eye', 'look_at', 'up', 'fov', 'width', 'height')");
    CHECK_THAT(errorAfter([](Json& j) { j["render"]["sample"] = 30; }),
               Contains("/render/sample: unknown key 'sample'; (the render block takes 'spp', "
                        "'seed', 'threads', 'exposure', 'max_depth')"));
    CHECK(errorAfter([](Json& j) { j["render"]["maxdepth"] = 8; }) ==
          "test.json: /render/maxdepth: unknown key 'maxdepth'; did you mean 'max_depth'? (the "
          "render block takes 'spp', 'seed', 'threads', 'exposure', 'max_depth')");
    CHECK_THAT(errorAfter([](Json& j) {
                   j["materials"]["white"]["difuse"] = {1, 1, 1};
               }),
               Contains("/materials/white/difuse: unknown key 'difuse'; did you mean 'diffuse'?"));
    CHECK_THAT(errorAfter([](Json& j) {
                   j["shapes"][3]["colour"] = {1, 1, 1};
               }),
               Contains("/shapes/3/colour: unknown key 'colour'; (a disc takes 'type', "
                        "'material', 'center', 'normal', 'radius')"));
    // Top-level keys are checked before the blocks, so a misspelt "lights" is not reported
    // as a scene without lights.
    CHECK_THAT(errorAfter([](Json& j) {
                   j["light"] = j["lights"];
                   j.erase("lights");
               }),
               Contains("test.json: /light: unknown key 'light'; did you mean 'lights'?"));
    // A missing key is not "corrected" to a present sibling key: edge1 missing, edge2 given.
    CHECK_THAT(errorAfter([](Json& j) { j["shapes"][2].erase("edge1"); }),
               Contains("test.json: /shapes/2: missing key 'edge1'; a quad needs 'edge1'"));
    // Keys with '/' or '~' are escaped in the path (RFC 6901).
    CHECK_THAT(errorAfter([](Json& j) {
                   j["materials"]["a/b~c"] = {{"x", 1}};
               }),
               Contains("/materials/a~1b~0c/x: unknown key 'x'"));
}

TEST_CASE("Scene file: a key given twice in one object is an error", "[scene_file]") {
    CHECK_THAT(errorOf(R"({"shapes": [{"type": "sphere"}, {"radius": 1, "radius": 2}]})"),
               Contains("test.json: /shapes/1/radius: duplicate key 'radius'; each key may "
                        "appear once"));
    CHECK_THAT(errorOf(R"({"camera": {"eye": [[1], {"a": 1}, 3]}, "camera": {}})"),
               Contains("test.json: /camera: duplicate key 'camera'"));
    CHECK_THAT(errorOf(R"({"x": [[], [[1], {"k": 1, "k": 2}]]})"),
               Contains("test.json: /x/1/1/k: duplicate key 'k'"));
}

TEST_CASE("Scene file: missing keys, unknown types and undefined materials list what is valid",
          "[scene_file]") {
    CHECK(errorAfter([](Json& j) { j["shapes"][0].erase("radius"); }) ==
          "test.json: /shapes/0: missing key 'radius'; a sphere needs 'radius': a number > 0");
    CHECK_THAT(errorAfter([](Json& j) { j["lights"][1].erase("radiance"); }),
               Contains("/lights/1: missing key 'radiance'; a disc light needs 'radiance'"));
    CHECK_THAT(errorAfter([](Json& j) { j["shapes"][0].erase("type"); }),
               Contains("/shapes/0: missing key 'type'; a shape needs 'type': one of 'sphere', "
                        "'triangle', 'quad', 'disc'"));
    CHECK(errorAfter([](Json& j) { j["shapes"][0]["type"] = "sphre"; }) ==
          "test.json: /shapes/0/type: unknown shape type 'sphre'; did you mean 'sphere'? (valid "
          "types: 'sphere', 'triangle', 'quad', 'disc')");
    CHECK_THAT(errorAfter([](Json& j) { j["lights"][0]["type"] = "point"; }),
               Contains("/lights/0/type: unknown shape type 'point'; (valid types: 'sphere', "
                        "'triangle', 'quad', 'disc')"));
    CHECK(errorAfter([](Json& j) { j["shapes"][2]["material"] = "whte"; }) ==
          "test.json: /shapes/2/material: no material named 'whte'; did you mean 'white'? "
          "(defined: 'glossy', 'white')");
    CHECK_THAT(errorAfter([](Json& j) {
                   j.erase("materials");
                   j["shapes"].erase(1);
               }),
               Contains("/shapes/0/material: no material named 'white'; (no materials are "
                        "defined: add a \"materials\" block"));
}

TEST_CASE("Scene file: lights and shapes are kept apart", "[scene_file]") {
    CHECK_THAT(errorAfter([](Json& j) { j["lights"][0]["material"] = "white"; }),
               Contains("test.json: /lights/0/material: a light has no material"));
    CHECK_THAT(errorAfter([](Json& j) {
                   j["shapes"][0]["radiance"] = {1, 1, 1};
               }),
               Contains("test.json: /shapes/0/radiance: a shape does not emit; to make it a "
                        "light, move it to \"lights\""));
    CHECK_THAT(errorAfter([](Json& j) { j.erase("lights"); }),
               Contains("test.json: top level: the scene has no lights"));
    CHECK_THAT(errorAfter([](Json& j) { j["lights"] = Json::array(); }),
               Contains("test.json: /lights: the scene has no lights"));
}

TEST_CASE("Scene file: degenerate geometry is rejected at load, naming the place", "[scene_file]") {
    CHECK_THAT(errorAfter([](Json& j) {
                   j["shapes"][2]["edge2"] = {0, 0, -3};
               }),
               Contains("test.json: /shapes/2/edge2: the quad has zero area (edge1 [0, 0, 10] "
                        "and edge2 [0, 0, -3] are parallel or zero)"));
    CHECK_THAT(errorAfter([](Json& j) {
                   j["lights"][0]["edge1"] = {0, 0, 0};
               }),
               Contains("/lights/0/edge2: the quad has zero area"));
    CHECK_THAT(errorAfter([](Json& j) {
                   j["shapes"][1]["vertices"][2] = {2, 0, 0};
               }),
               Contains("test.json: /shapes/1/vertices: the triangle has zero area (its vertices "
                        "are collinear or coincide)"));
    CHECK_THAT(errorAfter([](Json& j) {
                   j["lights"][2]["vertices"][1] = {0, 3, 0};
               }),
               Contains("/lights/2/vertices: the triangle has zero area"));
    // Collinear up to rounding (not exactly zero area) is still degenerate.
    CHECK_THAT(errorAfter([](Json& j) {
                   j["shapes"][1]["vertices"] = {{0.1, 0.2, 0.3}, {0.4, 0.5, 0.6}, {0.7, 0.8, 0.9}};
               }),
               Contains("/shapes/1/vertices: the triangle has zero area"));
    CHECK_THAT(errorAfter([](Json& j) {
                   j["shapes"][3]["normal"] = {0, 0, 0};
               }),
               Contains("test.json: /shapes/3/normal: the normal is [0, 0, 0]; expected a "
                        "non-zero direction"));
    CHECK_THAT(errorAfter([](Json& j) { j["lights"][1]["radius"] = -1; }),
               Contains("/lights/1/radius: got -1; expected a radius > 0"));
    CHECK_THAT(errorAfter([](Json& j) { j["shapes"][0]["radius"] = -0.5; }),
               Contains("/shapes/0/radius: got -0.5; expected a radius > 0"));
    CHECK_THAT(errorAfter([](Json& j) { j["lights"][3]["radius"] = 0; }),
               Contains("/lights/3/radius: got 0; expected a radius > 0"));
}

TEST_CASE("Scene file: tiny, huge and thin but valid geometry loads", "[scene_file]") {
    for (double scale : {1e-6, 1e6}) {
        Json j = validScene();
        auto scaleVector = [scale](Json& v) {
            for (Json& x : v)
                x = x.get<double>() * scale;
        };
        for (const char* block : {"shapes", "lights"}) {
            for (Json& shape : j[block]) {
                for (const char* key : {"center", "corner", "edge1", "edge2"})
                    if (shape.contains(key)) scaleVector(shape[key]);
                if (shape.contains("vertices"))
                    for (Json& v : shape["vertices"])
                        scaleVector(v);
                if (shape.contains("radius"))
                    shape["radius"] = shape["radius"].get<double>() * scale;
            }
        }
        scaleVector(j["camera"]["eye"]);
        scaleVector(j["camera"]["look_at"]);
        Scene s = parseScene(j.dump(), "t.json");
        CHECK(s.spheres[0].radius == Approx(scale));
        CHECK(isFinite(s.quads[0].normal()));
    }
    Json j = validScene();
    j["shapes"][3]["normal"] = {1e-200, 0, 0}; // a valid direction, however short
    j["shapes"][1]["vertices"] = {{0, 0, 0}, {1, 0, 0}, {0.5, 1e-6, 0}}; // thin, not degenerate
    Scene s = parseScene(j.dump(), "t.json");
    CHECK(s.discs[0].normal == Vec3(1, 0, 0));
    CHECK(s.triangles[0].area() > 0.0);
}

TEST_CASE("Scene file: camera, render and material values out of range are rejected",
          "[scene_file]") {
    CHECK_THAT(errorAfter([](Json& j) {
                   j["camera"]["up"] = {0, 0, 0};
               }),
               Contains("test.json: /camera/up: the up vector is zero"));
    CHECK_THAT(errorAfter([](Json& j) {
                   j["camera"]["up"] = {0, -1, -10};
               }), // along eye - look_at
               Contains("test.json: /camera/up: the up vector [0, -1, -10] is parallel to the "
                        "view direction"));
    CHECK_THAT(errorAfter([](Json& j) {
                   j["camera"]["eye"] = {0, 5, 0};
                   j["camera"]["look_at"] = {0, 0, 0};
                   j["camera"].erase("up");
               }),
               Contains("test.json: /camera: \"up\" is left out, and the up vector [0, 1, 0] is "
                        "parallel"));
    CHECK_THAT(errorAfter([](Json& j) { j["camera"]["look_at"] = j["camera"]["eye"]; }),
               Contains("test.json: /camera/look_at: look_at [0, 1, 5] is the eye point"));
    for (double fov : {0.0, 180.0, -10.0, 200.0})
        CHECK_THAT(errorAfter([fov](Json& j) { j["camera"]["fov"] = fov; }),
                   Contains("/camera/fov: got ") && Contains("strictly between 0 and 180"));
    CHECK(parseScene(
              [] {
                  Json j = validScene();
                  j["camera"]["fov"] = 179.5;
                  return j.dump();
              }(),
              "t.json")
              .camera.fovY() == 179.5);
    CHECK_THAT(errorAfter([](Json& j) { j["camera"]["width"] = 0; }),
               Contains("/camera/width: got 0; expected a whole number in [1, 16384]"));
    CHECK_THAT(errorAfter([](Json& j) { j["camera"]["height"] = 16385; }),
               Contains("/camera/height: got 16385; expected a whole number in [1, 16384]"));
    CHECK_THAT(errorAfter([](Json& j) { j["camera"]["height"] = 1e10; }),
               Contains("/camera/height: got 1e+10; expected a whole number in [1, 16384]"));
    CHECK_THAT(errorAfter([](Json& j) { j["render"]["spp"] = 0; }),
               Contains("/render/spp: got 0; expected a whole number in [1, 16777216]"));
    CHECK_THAT(errorAfter([](Json& j) { j["render"]["threads"] = -1; }),
               Contains("/render/threads: got -1; expected a whole number in [0, 4096]"));
    CHECK_THAT(errorAfter([](Json& j) { j["render"]["exposure"] = 100; }),
               Contains("/render/exposure: got 100; expected an exposure in stops within ±64"));
    CHECK_THAT(errorAfter([](Json& j) {
                   j["lights"][0]["radiance"] = {1, -0.5, 1};
               }),
               Contains("test.json: /lights/0/radiance/1: got -0.5; expected a radiance ≥ 0"));
    CHECK_THAT(errorAfter([](Json& j) {
                   j["lights"][0]["radiance"] = {0, 0, 0};
               }),
               Contains("/lights/0/radiance: the radiance is [0, 0, 0], so the light emits "
                        "nothing"));
    CHECK_THAT(errorAfter([](Json& j) {
                   j["materials"]["white"]["diffuse"] = {0.7, 1.2, 0.7};
               }),
               Contains("/materials/white/diffuse/1: got 1.2; expected an albedo in [0, 1]"));
    CHECK_THAT(errorAfter([](Json& j) {
                   j["materials"]["white"]["diffuse"] = {-0.1, 0, 0};
               }),
               Contains("/materials/white/diffuse/0: got -0.1; expected an albedo in [0, 1]"));
    CHECK_THAT(errorAfter([](Json& j) {
                   j["materials"]["glossy"]["specular"] = {0.5, 0.8, 0.5};
               }),
               Contains("/materials/glossy: diffuse + specular is 1.1 in the green channel"));
    CHECK_THAT(errorAfter([](Json& j) { j["materials"]["glossy"]["exponent"] = -1; }),
               Contains("/materials/glossy/exponent: got -1; expected a Phong exponent ≥ 0"));
    // Exactly 1 in total (0.3 + 0.7 rounds above 1) is energy-conserving and accepted.
    Json j = validScene();
    j["materials"]["glossy"]["diffuse"] = {0.3, 0.1, 0.9};
    j["materials"]["glossy"]["specular"] = {0.7, 0.9, 0.1};
    CHECK_NOTHROW(parseScene(j.dump(), "t.json"));
}

TEST_CASE("Scene file: render.max_depth is a whole number of bounces in [1, 1000], default 5",
          "[scene_file]") {
    auto depthOf = [](const Json& value) {
        Json j = validScene();
        j["render"]["max_depth"] = value;
        return parseScene(j.dump(), "t.json").render.maxDepth;
    };
    CHECK(depthOf(1) == 1); // direct light only
    CHECK(depthOf(8) == 8);
    CHECK(depthOf(1000) == 1000);
    CHECK(depthOf(8.0) == 8); // a whole float is fine, as for spp
    Json j = validScene();
    j["render"].erase("max_depth");
    CHECK(parseScene(j.dump(), "t.json").render.maxDepth == 5);

    for (int depth : {0, -1, 1001})
        CHECK(errorAfter([depth](Json& k) { k["render"]["max_depth"] = depth; }) ==
              "test.json: /render/max_depth: got " + std::to_string(depth) +
                  "; expected a whole number in [1, 1000]");
    CHECK(errorAfter([](Json& k) { k["render"]["max_depth"] = 1e6; }) ==
          "test.json: /render/max_depth: got 1000000; expected a whole number in [1, 1000]");
    CHECK(errorAfter([](Json& k) { k["render"]["max_depth"] = 2.5; }) ==
          "test.json: /render/max_depth: got 2.5, not a whole number; expected a whole number in "
          "[1, 1000]");
    CHECK(errorAfter([](Json& k) { k["render"]["max_depth"] = "8"; }) ==
          "test.json: /render/max_depth: got the string \"8\"; expected a whole number in [1, "
          "1000]");
    CHECK(errorAfter([](Json& k) { k["render"]["max_depth"] = true; }) ==
          "test.json: /render/max_depth: got true; expected a whole number in [1, 1000]");
    CHECK(errorAfter([](Json& k) { k["render"]["max_depth"] = nullptr; }) ==
          "test.json: /render/max_depth: got null; expected a whole number in [1, 1000]");
}

TEST_CASE("Scene file: missing, unreadable, empty and non-object files", "[scene_file]") {
    std::string missing = "/nonexistent_dir_mclab/none.json";
    try {
        loadScene(missing);
        FAIL("no error for a missing file");
    } catch (const SceneError& e) {
        CHECK_THAT(e.what(), StartsWith(missing + ": cannot open: No such file or directory; "
                                                  "check the path"));
    }
    auto dir = std::filesystem::temp_directory_path();
    try {
        loadScene(dir.string());
        FAIL("no error for a directory");
    } catch (const SceneError& e) {
        CHECK_THAT(e.what(), Contains("cannot read: it is a directory"));
    }

    auto unreadable = tempFile("unreadable.json", "{}");
    std::filesystem::permissions(unreadable, std::filesystem::perms::none);
    if (std::FILE* probe = std::fopen(unreadable.c_str(), "rb")) {
        std::fclose(probe); // running as root: permissions do not apply, so nothing to test
        WARN("skipped the unreadable-file check: this user can read a file of mode 000");
    } else {
        try {
            loadScene(unreadable.string());
            FAIL("no error for an unreadable file");
        } catch (const SceneError& e) {
            CHECK_THAT(e.what(), Contains(": cannot open: Permission denied; check the file's "
                                          "permissions"));
        }
    }
    std::filesystem::remove(unreadable);

    for (const char* blank : {"", "  \n\t\n", "\xEF\xBB\xBF\n"}) {
        auto empty = tempFile("empty.json", blank);
        try {
            loadScene(empty.string());
            FAIL("no error for an empty file");
        } catch (const SceneError& e) {
            CHECK(std::string(e.what()) == empty.string() +
                                               ": the file is empty; expected one JSON "
                                               "object describing a scene (see "
                                               "docs/scene-format.md)");
        }
        std::filesystem::remove(empty);
    }

    CHECK_THAT(errorOf("[1, 2, 3]"), StartsWith("test.json: top level: got an array of 3 elements; "
                                                "expected one JSON object {...}"));
    CHECK_THAT(errorOf("42"), StartsWith("test.json: top level: got the number 42; expected"));
    CHECK_THAT(errorOf("{\"bogus\": 1}"),
               StartsWith("test.json: /bogus: unknown key 'bogus'; (a scene takes 'name', "
                          "'description', 'camera', 'render', 'materials', 'shapes', 'lights')"));

    // A file on disk loads like its text, and its messages name the path as given.
    auto good = tempFile("good.json", validScene().dump(2));
    CHECK(loadScene(good.string()).lights.size() == 4);
    Json j = validScene();
    j["shapes"][0]["radius"] = -1;
    auto bad = tempFile("bad.json", j.dump(2));
    try {
        loadScene(bad.string());
        FAIL("no error for a bad file");
    } catch (const SceneError& e) {
        CHECK_THAT(e.what(), StartsWith(bad.string() + ": /shapes/0/radius: got -1"));
    }
    std::filesystem::remove(good);
    std::filesystem::remove(bad);
}

TEST_CASE("Scene file: every scene in scenes/ loads and is lit", "[scene_file]") {
    const std::filesystem::path dir = std::filesystem::path(MCLAB_SOURCE_DIR) / "scenes";
    REQUIRE(std::filesystem::is_directory(dir));
    int count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (entry.path().extension() != ".json") continue;
        INFO(entry.path().string());
        Scene s = loadScene(entry.path().string());
        ++count;
        CHECK(!s.lights.empty());
        // The camera looks at something: the centre ray hits the scene.
        Hit hit;
        Ray centre = s.camera.generateRay(0.5 * s.camera.width(), 0.5 * s.camera.height());
        CHECK(s.intersect(centre, hit));
        // Every light's front side faces the point the camera looks at, so it lights the view.
        for (const Light& light : s.lights) {
            if (light.shape == ShapeKind::Sphere) continue;
            Vec3 n, p;
            if (light.shape == ShapeKind::Quad) {
                n = s.quads[light.shapeIndex].normal();
                p = s.quads[light.shapeIndex].corner;
            } else if (light.shape == ShapeKind::Disc) {
                n = s.discs[light.shapeIndex].normal;
                p = s.discs[light.shapeIndex].center;
            } else {
                n = s.triangles[light.shapeIndex].normal();
                p = s.triangles[light.shapeIndex].p0;
            }
            CHECK(glm::dot(n, s.camera.lookAt() - p) > 0.0);
        }
    }
    CHECK(count >= 2);

    // The main demo scene: its quad light hangs above the floor and faces down.
    Scene main = loadScene((dir / "spheres_quad_light.json").string());
    REQUIRE(main.lights.size() == 1);
    REQUIRE(main.lights[0].shape == ShapeKind::Quad);
    CHECK(main.quads[main.lights[0].shapeIndex].normal().y == Approx(-1.0));
    CHECK(main.spheres.size() >= 3);
    Scene gallery = loadScene((dir / "shapes_gallery.json").string());
    CHECK(gallery.spheres.size() >= 1);
    CHECK(gallery.triangles.size() >= 2); // one shape, one light
    CHECK(gallery.discs.size() >= 2);
    CHECK(gallery.quads.size() >= 1);
}

namespace {

/// The corners of a triangle or quad primitive; empty for spheres and discs.
std::vector<Vec3> cornersOf(const Scene& s, std::uint32_t primitive) {
    const Primitive& p = s.primitives[primitive];
    if (p.kind == ShapeKind::Triangle) {
        const Triangle& t = s.triangles[p.index];
        return {t.p0, t.p1, t.p2};
    }
    if (p.kind == ShapeKind::Quad) {
        const Quad& q = s.quads[p.index];
        return {q.pointAt(0, 0), q.pointAt(1, 0), q.pointAt(1, 1), q.pointAt(0, 1)};
    }
    return {};
}

Vec3 frontNormalOf(const Scene& s, std::uint32_t primitive) {
    const Primitive& p = s.primitives[primitive];
    return p.kind == ShapeKind::Triangle ? s.triangles[p.index].normal()
                                         : s.quads[p.index].normal();
}

Vec3 centroidOf(const std::vector<Vec3>& points) {
    Vec3 sum(0.0);
    for (const Vec3& p : points)
        sum += p;
    return sum / double(points.size());
}

/// The material name of what the camera ray through image position (x, y) meets first.
std::string materialSeenAt(const Scene& s, double x, double y) {
    Hit hit;
    if (!s.intersect(s.camera.generateRay(x, y), hit)) return "(nothing)";
    return s.materialOf(hit.primitive).name;
}

/// Checks a closed-but-for-the-front box scene: its walls are the planar shapes (lights
/// excluded) that have all the scene's geometry on one side of their plane (within 1% of the
/// scene's size: a measured wall is not quite flat); each must face the box's centre. Every other
/// planar shape belongs to a block (the shapes that share corners); each must face away from its
/// block, all of whose corners lie behind its plane. Returns the number of walls.
int checkBoxFacesInsideAndBlocksOutside(const Scene& s) {
    std::vector<std::uint32_t> planar;
    Bounds3 all;
    for (std::uint32_t i = 0; i < s.primitives.size(); ++i) {
        if (s.lightOf(i) || cornersOf(s, i).empty()) continue;
        planar.push_back(i);
        all.extend(s.primitiveBounds(i));
    }
    const Vec3 centre = all.centroid();
    const double tolerance = 0.01 * glm::length(all.diagonal());
    std::vector<std::uint32_t> walls, blockFaces;
    for (std::uint32_t i : planar) {
        const Vec3 n = frontNormalOf(s, i), p0 = cornersOf(s, i)[0];
        double lo = 0.0, hi = 0.0;
        for (std::uint32_t j : planar)
            for (const Vec3& v : cornersOf(s, j)) {
                lo = std::min(lo, glm::dot(n, v - p0));
                hi = std::max(hi, glm::dot(n, v - p0));
            }
        (lo > -tolerance || hi < tolerance ? walls : blockFaces).push_back(i);
    }
    for (std::uint32_t i : walls) {
        INFO("wall: primitive " << i << " (" << s.materialOf(i).name << ")");
        const std::vector<Vec3> corners = cornersOf(s, i);
        CHECK(glm::dot(frontNormalOf(s, i), centre - centroidOf(corners)) > 0.0);
    }
    // Blocks: the faces that share a corner, grouped transitively.
    auto shareCorner = [&](std::uint32_t a, std::uint32_t b) {
        for (const Vec3& u : cornersOf(s, a))
            for (const Vec3& v : cornersOf(s, b))
                if (glm::length(u - v) < 1e-4 * tolerance) return true;
        return false;
    };
    std::vector<int> block(blockFaces.size(), -1);
    int blocks = 0;
    for (std::size_t seed = 0; seed < blockFaces.size(); ++seed) {
        if (block[seed] >= 0) continue;
        block[seed] = blocks;
        for (bool grew = true; grew;) {
            grew = false;
            for (std::size_t a = 0; a < blockFaces.size(); ++a) {
                if (block[a] != blocks) continue;
                for (std::size_t b = 0; b < blockFaces.size(); ++b) {
                    if (block[b] < 0 && shareCorner(blockFaces[a], blockFaces[b])) {
                        block[b] = blocks;
                        grew = true;
                    }
                }
            }
        }
        ++blocks;
    }
    CHECK(blocks == 2);
    for (std::size_t a = 0; a < blockFaces.size(); ++a) {
        INFO("block " << block[a] << " face: primitive " << blockFaces[a]);
        const Vec3 n = frontNormalOf(s, blockFaces[a]), p0 = cornersOf(s, blockFaces[a])[0];
        double hi = -kInfinity;
        for (std::size_t b = 0; b < blockFaces.size(); ++b)
            if (block[b] == block[a])
                for (const Vec3& v : cornersOf(s, blockFaces[b]))
                    hi = std::max(hi, glm::dot(n, v - p0));
        CHECK(hi < 1e-4 * tolerance); // every corner of the block behind or on the face
    }
    return int(walls.size());
}

} // namespace

TEST_CASE("Scene file: the lab 7 Cornell boxes' walls face inside, their blocks' faces outside",
          "[scene_file]") {
    const std::filesystem::path dir = std::filesystem::path(MCLAB_SOURCE_DIR) / "scenes";
    struct Box {
        const char* file;
        int walls;      // planar wall shapes: measured walls are 2 triangles each
        bool redOnLeft; // Cornell's photographs: red on the left; Shirley's book: on the right
    };
    for (const Box& box :
         {Box{"lab7_cornell.json", 10, true}, Box{"lab7_cornell_glossy.json", 10, true},
          Box{"lab7_cornell_troyl.json", 5, false}}) {
        INFO(box.file);
        const Scene s = loadScene((dir / box.file).string());
        REQUIRE(s.lights.size() == 1);
        const Light& light = s.lights[0];
        REQUIRE(light.shape == ShapeKind::Quad);
        CHECK(s.quads[light.shapeIndex].normal().y == Approx(-1.0)); // a ceiling light, facing down
        CHECK(s.render.maxDepth > 1); // a path tracer's scene: indirect light too
        CHECK(checkBoxFacesInsideAndBlocksOutside(s) == box.walls);
        // The camera sees the coloured walls on the expected sides, the light in the middle.
        const double w = s.camera.width(), h = s.camera.height();
        CHECK(materialSeenAt(s, 0.03 * w, 0.5 * h) == (box.redOnLeft ? "red" : "green"));
        CHECK(materialSeenAt(s, 0.97 * w, 0.5 * h) == (box.redOnLeft ? "green" : "red"));
        Hit hit;
        REQUIRE(s.intersect(s.camera.generateRay(0.5 * w, 0.03 * h), hit));
        CHECK(s.materialOf(hit.primitive).name == "white"); // the ceiling, above the light
        bool lightSeen = false;
        for (double x = 0.3 * w; x < 0.7 * w && !lightSeen; x += 1.0)
            for (double y = 0.0; y < 0.2 * h && !lightSeen; y += 1.0)
                lightSeen = s.intersect(s.camera.generateRay(x, y), hit) &&
                            s.lightOf(hit.primitive) != nullptr;
        CHECK(lightSeen);
    }
    // The glossy box differs from the diffuse one in its blocks' materials only.
    const Scene diffuse = loadScene((dir / "lab7_cornell.json").string());
    const Scene glossy = loadScene((dir / "lab7_cornell_glossy.json").string());
    REQUIRE(glossy.primitives.size() == diffuse.primitives.size());
    int glossyShapes = 0;
    for (std::uint32_t i = 0; i < glossy.primitives.size(); ++i) {
        CHECK(cornersOf(glossy, i) == cornersOf(diffuse, i));
        const Material& m = glossy.materialOf(i);
        if (m.isGlossy()) {
            ++glossyShapes;
            CHECK(maxComponent(m.diffuse + m.specular) <= 1.0);
        } else {
            CHECK(m.name == diffuse.materialOf(i).name);
        }
    }
    CHECK(glossyShapes == 12); // two blocks of 6 faces (a top of 2 triangles, 4 sides)
}

TEST_CASE("Scene file: every plate of lab7_veach mirrors four equal-power lights to the camera",
          "[scene_file]") {
    const Scene s = loadScene(
        (std::filesystem::path(MCLAB_SOURCE_DIR) / "scenes" / "lab7_veach.json").string());
    REQUIRE(s.lights.size() == 5); // four lights in a row and a fill light
    const Camera& c = s.camera;
    const Vec3 forward = glm::normalize(c.lookAt() - c.eye());
    const Vec3 right = glm::normalize(glm::cross(forward, c.up()));
    const Vec3 up = glm::cross(right, forward);
    const double tanHalf = std::tan(0.5 * c.fovY() * kPi / 180.0);
    const double aspect = double(c.width()) / c.height();
    auto inImage = [&](const Vec3& p) {
        const Vec3 d = p - c.eye();
        const double z = glm::dot(d, forward);
        return z > 0.0 && std::fabs(glm::dot(d, right) / z) < tanHalf * aspect &&
               std::fabs(glm::dot(d, up) / z) < tanHalf;
    };
    std::vector<double> exponents;
    for (std::uint32_t plate = 0; plate < s.primitives.size(); ++plate) {
        const Material& m = s.materialOf(plate);
        if (!m.isGlossy()) continue;
        exponents.push_back(m.exponent);
        INFO("plate " << plate << " (" << m.name << ")");
        REQUIRE(s.primitives[plate].kind == ShapeKind::Quad);
        const Quad& q = s.quads[s.primitives[plate].index];
        const Vec3 n = q.normal();
        // The camera's mirror image in the plate's plane; the line from it to a light's centre
        // crosses the plane at the point where the camera sees that light mirrored.
        const Vec3 mirroredEye = c.eye() - 2.0 * glm::dot(c.eye() - q.corner, n) * n;
        std::vector<const Light*> mirrored;
        for (const Light& light : s.lights) {
            REQUIRE(light.shape == ShapeKind::Sphere);
            const Vec3 centre = s.spheres[light.shapeIndex].center;
            const Vec3 toLight = centre - mirroredEye;
            const Vec3 p =
                mirroredEye + glm::dot(q.corner - mirroredEye, n) / glm::dot(toLight, n) * toLight;
            Hit hit;
            if (!inImage(p) ||
                !s.intersect(Ray{c.eye(), glm::normalize(p - c.eye()), kInfinity}, hit) ||
                hit.primitive != plate)
                continue; // off the plate, or hidden behind another plate
            const Ray reflected = spawnRay(hit.surface.p, hit.surface.pError, hit.surface.n,
                                           glm::normalize(centre - hit.surface.p));
            Hit seen;
            if (s.intersect(reflected, seen) && seen.primitive == light.primitive)
                mirrored.push_back(&light);
        }
        REQUIRE(mirrored.size() == 4);
        // Equal power, pi L 4 pi R^2 (summed over the channels), from radii spanning 100x.
        double smallest = kInfinity, largest = 0.0;
        for (const Light* light : mirrored) {
            const double r = s.spheres[light->shapeIndex].radius;
            smallest = std::min(smallest, r);
            largest = std::max(largest, r);
            const Light& first = *mirrored[0];
            const double r0 = s.spheres[first.shapeIndex].radius;
            const Vec3& l = light->radiance;
            const Vec3& l0 = first.radiance;
            CHECK((l.x + l.y + l.z) * r * r ==
                  Approx((l0.x + l0.y + l0.z) * r0 * r0).epsilon(1e-6));
        }
        CHECK(largest / smallest == Approx(100.0));
    }
    std::sort(exponents.begin(), exponents.end());
    CHECK(exponents == std::vector<double>{10, 100, 1000, 10000});
    CHECK(s.render.maxDepth == 1); // Veach's figure: direct light only
}

TEST_CASE("Scene file: the example in docs/scene-format.md loads", "[scene_file]") {
    const auto doc = std::filesystem::path(MCLAB_SOURCE_DIR) / "docs" / "scene-format.md";
    std::ifstream in(doc);
    REQUIRE(in);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::size_t start = text.find("```json\n");
    REQUIRE(start != std::string::npos);
    start += 8;
    std::size_t end = text.find("```", start);
    REQUIRE(end != std::string::npos);
    Scene s = parseScene(text.substr(start, end - start), doc.string());
    CHECK(s.name == "spheres_quad_light");
    CHECK(s.lights.size() == 1);
    CHECK(s.materials.size() == 2);
}
