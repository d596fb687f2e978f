// The course's reference images for the lab programs of labs 4-6: the reference solution's
// high-sample render of a lab program's scene, with the same camera rays as the program's own
// renders (same resolution, same seed), stored in the repository. A lab program measures the
// student's relMSE against it, so the student's error is never measured against the student's
// own code.
//
// Where they live: ROOT/autograder/references/course/<lab>/<scene>_<W>x<H>_seed<S>.mcref, one
// file per (lab, scene, width, height, seed); `lab` is the lab's folder ("05_sphere_light"),
// `scene` the scene file's stem ("lab5_small").
//
// The file: a text header, then the pixels.
//   mclab course reference 1\n
//   width W\n height H\n seed S\n spp N\n scene_hash H (16 hex digits)\n
//   log2_min A\n log2_max B\n produced_by TEXT\n end\n
//   then a zlib stream of W·H·3 16-bit codes (RGB interleaved, rows from the top), stored as all
//   high bytes, then all low bytes (the high bytes are smooth, so they compress well).
// A code c is a channel value v ≥ 0 on a log scale: c = 0 is v = 0, and c in [1, 65535] is
// v = 2^(A + (c − 1)·(B − A)/65534). A and B are whole numbers of stops around the image's
// smallest positive and largest values, so a value is off by at most half a step,
// (B − A)/131068 stops: a relative error below 2.2e-4 for B − A ≤ 40 stops, a relMSE below
// 5e-8, far below that of any render a lab program compares with it.
#pragma once

#include "mc/image.h"

#include <cstdint>
#include <optional>
#include <string>

namespace mc {

struct CourseReference {
    Image image;                 ///< linear radiance, every channel finite and ≥ 0
    int spp = 0;                 ///< samples per camera hit of the render (≥ 1)
    std::uint64_t seed = 0;      ///< the render's seed: the one its camera rays were drawn with
    std::uint64_t sceneHash = 0; ///< sceneTextHash() of the scene file it was rendered from
    std::string producedBy;      ///< one line, e.g. "lab05_sphere_light_solution, cone"
};

/// FNV-1a 64 of a scene file's text with every '\r' left out, so that a checkout with CRLF line
/// endings hashes as the repository's file does.
std::uint64_t sceneTextHash(const std::string& text);

/// ROOT/autograder/references/course.
std::string courseReferenceDir(const std::string& root);
/// ROOT/autograder/references/course/<lab>/<scene>_<W>x<H>_seed<S>.mcref.
std::string courseReferencePath(const std::string& root, const std::string& lab,
                                const std::string& scene, int width, int height,
                                std::uint64_t seed);

// Writer and reader return false and, if `error` is non-null, set it to a message naming the
// file and what is wrong. The writer creates the folder if needed and writes through
// writeTextFileAtomically (a temporary file renamed over PATH), so PATH is never half written.

/// Write `reference`. Fails (writing nothing) on an empty image, a NaN, Inf or negative channel,
/// spp < 1, or a produced_by holding a newline.
bool writeCourseReference(const std::string& path, const CourseReference& reference,
                          std::string* error);

/// Read a file writeCourseReference wrote. Fails, leaving `reference` unchanged, on a missing
/// file, a wrong first line, a missing or malformed header field, a size beyond
/// kMaxPfmDimension, or pixel data that does not inflate to exactly W·H·3 codes.
bool readCourseReference(const std::string& path, CourseReference& reference, std::string* error);

/// The course reference a lab program renders against: the file for (lab, scene, width, height,
/// seed) under ROOT, whose scene_hash matches ROOT/scenes/<scene>.json as it is now. nullopt when
/// there is none, and `why` (if non-null) says why: no such file (another resolution, seed or
/// scene), a file that does not read, or a scene changed since the reference was made.
std::optional<CourseReference> findCourseReference(const std::string& root, const std::string& lab,
                                                   const std::string& scene, int width, int height,
                                                   std::uint64_t seed, std::string* why);

} // namespace mc
