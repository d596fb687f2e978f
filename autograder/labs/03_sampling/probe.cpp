// Lab 3 probe: evaluates the student's samplers and pdfs at the inputs the grader chooses
// (labs/03_sampling/inputs.h) and hands the numbers over the data channel. It judges nothing.
//
//   probe warp map=K n=N seed=S       -> "points": the map K (inputs.h Map) at uniformInputs(S, N)
//                                        (x, y per point; x, y, z for the triangle point);
//                                        "pick=i,j,...": only those inputs (the grader's replay)
//   probe rejection n=N seed=S        -> "points" (x, y), "draws": the numbers each call drew
//                                        (-1 once a call drew more than the cap, and after it)
//   probe jacobian map=K n=N seed=S   -> "points": the map at the 5 stencil inputs of each of
//                                        jacobianInputs(S, N); "pdf": the pdf at the centre image
//   probe pdf kind=K cells=C          -> "cell_means": the pdf (K: 0 disc, 1 triangle) averaged
//                                        over the lattice in each grid cell; "special": the pdf
//                                        at discPdfPoints() / trianglePdfPoints()
//   probe stress map=K                -> "points": the map at stressInputs(); for the triangle
//                                        point, at each of allTriangles() in turn, and "pdf" of
//                                        each

#include "labs/03_sampling/inputs.h"
#include "labs/probe_args.h"
#include "sampling.h"

#include <vector>

using namespace mc::grade;
using namespace mc::grade::lab3;

namespace {

void append(std::vector<double>& out, mc::Vec2 p) {
    out.push_back(p.x);
    out.push_back(p.y);
}

void append(std::vector<double>& out, const mc::Vec3& p) {
    out.push_back(p.x);
    out.push_back(p.y);
    out.push_back(p.z);
}

void evaluate(Map map, mc::Vec2 u, const TestTriangle& t, std::vector<double>& out) {
    switch (map) {
    case Map::Polar:
        return append(out, ::lab3::squareToDiscPolar(u));
    case Map::Concentric:
        return append(out, ::lab3::squareToDiscConcentric(u));
    case Map::Triangle:
        return append(out, ::lab3::squareToTriangle(u));
    case Map::TrianglePoint:
        return append(out, ::lab3::sampleTrianglePoint(t.p0, t.p1, t.p2, u));
    }
    throw std::runtime_error("probe: unknown map");
}

double pdfAt(Map map, mc::Vec2 image, const TestTriangle& t) {
    switch (map) {
    case Map::Polar:
    case Map::Concentric:
        return ::lab3::uniformDiscPdf(image);
    case Map::Triangle:
        return ::lab3::uniformTrianglePdf(image);
    case Map::TrianglePoint:
        return ::lab3::trianglePointPdf(t.p0, t.p1, t.p2);
    }
    throw std::runtime_error("probe: unknown map");
}

Map mapArg(const ProbeArgs& args) {
    const std::uint64_t k = probeArg(args, "map");
    if (k > 3) throw std::runtime_error("probe: map must be 0..3");
    return Map(k);
}

} // namespace

int main(int argc, char** argv) {
    return runProbe(argc, argv, [](const ProbeArgs& args, ChannelWriter& out) {
        const std::string& command = probeCommand(args);
        const TestTriangle tri = distributionTriangle();
        std::vector<double> points, extra;
        if (command == "warp") {
            const Map map = mapArg(args);
            const std::vector<mc::Vec2> us =
                uniformInputs(probeArg(args, "seed"), probeArg(args, "n"));
            for (std::uint64_t i : probePicks(args, us.size()))
                evaluate(map, us[i], tri, points);
            out.put("points", points);
        } else if (command == "rejection") {
            const std::uint64_t n = probeArg(args, "n");
            mc::Rng rng(probeArg(args, "seed"), 0x5e1);
            // Count the numbers a call drew by stepping a copy of the generator until it matches:
            // it works however the student draws. A call that drew more than the cap (or replaced
            // the generator) stops the counting, so a broken sampler cannot make this slow.
            const int cap = 512;
            bool counting = true;
            for (std::uint64_t i = 0; i < n; ++i) {
                mc::Rng before = rng;
                append(points, ::lab3::sampleDiscRejection(rng));
                int draws = 0;
                if (counting) {
                    while (before != rng && draws <= cap) {
                        before.uniform();
                        ++draws;
                    }
                    counting = before == rng;
                }
                extra.push_back(counting ? draws : -1.0);
            }
            out.put("points", points);
            out.put("draws", extra);
        } else if (command == "jacobian") {
            const Map map = mapArg(args);
            for (const mc::Vec2& u : jacobianInputs(probeArg(args, "seed"), probeArg(args, "n"))) {
                for (const mc::Vec2& s : jacobianStencil(u))
                    evaluate(map, s, tri, points);
                mc::Vec2 image = map == Map::Polar        ? ::lab3::squareToDiscPolar(u)
                                 : map == Map::Concentric ? ::lab3::squareToDiscConcentric(u)
                                 : map == Map::Triangle   ? ::lab3::squareToTriangle(u)
                                                          : mc::Vec2(0.0);
                extra.push_back(pdfAt(map, image, tri));
            }
            out.put("points", points);
            out.put("pdf", extra);
        } else if (command == "pdf") {
            const bool disc = probeArg(args, "kind") == 0;
            const int cells = int(probeArg(args, "cells"));
            const Grid g = disc ? discGrid(cells) : triangleGrid(cells);
            auto pdf = [disc](mc::Vec2 p) {
                return disc ? ::lab3::uniformDiscPdf(p) : ::lab3::uniformTrianglePdf(p);
            };
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const double w = g.cx(i + 1) - g.cx(i), h = g.cy(j + 1) - g.cy(j);
                    double sum = 0.0;
                    for (int k = 0; k < kLatticePoints; ++k) {
                        const mc::Vec2 l = latticePoint(k);
                        sum += pdf({g.cx(i) + w * l.x, g.cy(j) + h * l.y});
                    }
                    points.push_back(sum / kLatticePoints);
                }
            for (const PdfPoint& p : disc ? discPdfPoints() : trianglePdfPoints())
                extra.push_back(pdf(p.p));
            out.put("cell_means", points);
            out.put("special", extra);
        } else if (command == "stress") {
            const Map map = mapArg(args);
            const std::vector<mc::Vec2> us = stressInputs();
            if (map == Map::TrianglePoint) {
                for (const TestTriangle& t : allTriangles()) {
                    for (const mc::Vec2& u : us)
                        evaluate(map, u, t, points);
                    extra.push_back(::lab3::trianglePointPdf(t.p0, t.p1, t.p2));
                }
                out.put("pdf", extra);
            } else {
                for (const mc::Vec2& u : us)
                    evaluate(map, u, tri, points);
            }
            out.put("points", points);
        } else {
            throw std::runtime_error("probe: unknown command " + command);
        }
    });
}
