// Lab 7 (given): the material's BSDF. Its contract is in bsdf.h.
#include "bsdf.h"

#include "glossy.h" // lab 6: the Phong lobe
#include "mc/frame.h"
#include "mc/hemisphere.h"

namespace lab7 {

namespace {

double channelMean(const mc::Vec3& v) {
    return (v.x + v.y + v.z) / 3.0;
}

} // namespace

double diffuseChoiceProbability(const mc::Material& m) {
    const double d = channelMean(m.diffuse), s = channelMean(m.specular);
    return d + s > 0.0 ? d / (d + s) : 0.0;
}

mc::Vec3 bsdfEval(const mc::Material& m, const mc::Vec3& n, const mc::Vec3& wo,
                  const mc::Vec3& wi) {
    if (!(glm::dot(wi, n) > 0.0) || !(glm::dot(wo, n) > 0.0)) return mc::Vec3(0.0);
    mc::Vec3 f = m.diffuse * mc::kInvPi;
    if (m.isGlossy()) f += lab6::phongBrdf(m, n, wo, wi);
    return f;
}

double bsdfPdf(const mc::Material& m, const mc::Vec3& n, const mc::Vec3& wo, const mc::Vec3& wi) {
    const double cosI = glm::dot(wi, n);
    if (!(cosI > 0.0) || !(glm::dot(wo, n) > 0.0)) return 0.0;
    const double pDiffuse = diffuseChoiceProbability(m);
    double pdf = pDiffuse * cosI * mc::kInvPi;
    if (pDiffuse < 1.0 && m.isGlossy()) {
        const mc::Frame lobe(lab6::reflect(wo, n));
        pdf += (1.0 - pDiffuse) * lab6::phongLobePdf(lobe.toLocal(wi), m.exponent);
    }
    return pdf;
}

bool bsdfSample(const mc::Material& m, const mc::Vec3& n, const mc::Vec3& wo, double uChoice,
                mc::Vec2 u, BsdfSample& sample) {
    const double pDiffuse = diffuseChoiceProbability(m);
    if (!(glm::dot(wo, n) > 0.0) || (pDiffuse == 0.0 && !m.isGlossy())) return false;
    if (uChoice < pDiffuse)
        sample.wi = mc::Frame(n).toWorld(mc::squareToCosineHemisphere(u));
    else
        sample.wi = mc::Frame(lab6::reflect(wo, n)).toWorld(lab6::squareToPhongLobe(u, m.exponent));
    sample.pdf = bsdfPdf(m, n, wo, sample.wi);
    if (!(sample.pdf > 0.0)) return false; // below the surface (or on the lobe's rim)
    sample.weight = bsdfEval(m, n, wo, sample.wi) * (glm::dot(sample.wi, n) / sample.pdf);
    return true;
}

} // namespace lab7
