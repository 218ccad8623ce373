// libFuzzer target for the scene parser (docs/fuzzing.md, "libFuzzer targets"): the input bytes
// are a scene document's text, handed to scene::parse_scene (scene/json.hpp). The parser must
// never crash, hang or throw on any input (the sanitizers and libFuzzer's timeout catch the
// first two; an exception is caught here and aborts). A document it accepts must also
//   - pass scene::validate (the parser validates before it accepts), and
//   - round-trip: to_json_string of the scene, parsed again, is accepted and gives the same scene
//     (scene::bit_equal: every float bit-identical, so NaN equals NaN), and writing that scene
//     gives the same text.
// A violation prints what failed and the input to stderr and aborts, which libFuzzer reports
// as a crash with the input saved.
//
// Relative texture file paths resolve against the working directory (base_dir ""), like a
// scene file in the current folder.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "scene/json.hpp"
#include "scene/validate.hpp"
#include "scene/walk.hpp"

namespace {

namespace scene = rasterproof::scene;

[[noreturn]] void fail(std::string_view what, std::string_view input, const std::string& detail = "") {
  std::cerr << "scene_parser_fuzzer: " << what << "\n";
  if (!detail.empty()) std::cerr << detail << "\n";
  std::cerr << "input (" << input.size() << " bytes):\n" << input << "\n";
  std::abort();
}

std::string diagnostics(const std::vector<scene::Diagnostic>& errors) {
  std::string out;
  for (const scene::Diagnostic& d : errors) out += "  " + d.str() + "\n";
  return out;
}

void check(std::string_view text) {
  scene::LoadResult r = scene::parse_scene(text);
  if (r.ok() != r.errors.empty())
    fail(r.ok() ? "accepted a scene and reported errors" : "rejected a scene without a diagnostic", text,
         diagnostics(r.errors));
  if (!r.ok()) return;
  const scene::Scene& s = *r.scene;

  if (std::vector<scene::Diagnostic> v = scene::validate(s); !v.empty())
    fail("accepted a scene that scene::validate rejects", text, diagnostics(v));

  const std::string written = scene::to_json_string(s);
  scene::LoadResult back = scene::parse_scene(written);
  if (!back.ok())
    fail("the written scene does not parse again", text,
         "written:\n" + written + "\nerrors:\n" + diagnostics(back.errors));
  if (!scene::bit_equal(s, *back.scene))
    fail("the written scene parses to a different scene", text, "written:\n" + written);
  if (const std::string again = scene::to_json_string(*back.scene); again != written)
    fail("writing the round-tripped scene gives different text", text, "first:\n" + written + "\nsecond:\n" + again);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    check(text);
  } catch (const std::exception& e) {
    fail(std::string("exception escaped: ") + e.what(), text);
  } catch (...) {
    fail("a non-standard exception escaped", text);
  }
  return 0;
}
