#include "posterior_rows.hpp"

#include "rom/lanes.hpp"

namespace beltlab::rom {

using lanes::Lanes;

namespace {
// The two registers of a chunk's sixteen points.
struct ChunkLanes {
  Lanes low{}, high{};
};

ChunkLanes load_chunk(const double* p) {
  return {lanes::load(p), lanes::load(p + lanes::kWidth)};
}
}  // namespace

void posterior_rows(const PosteriorFactors& f, const Eigen::MatrixXd& k, const Eigen::MatrixXd& hb,
                    Eigen::MatrixXd& v_chunk, Eigen::Ref<Eigen::VectorXd> mean,
                    Eigen::Ref<Eigen::VectorXd> latent_variance) {
  const Eigen::Index rows = k.rows(), n = k.cols(), p = hb.cols();
  constexpr Eigen::Index kW = lanes::kWidth;
  v_chunk.resize(kPosteriorChunkRows, n);
  double* v = v_chunk.data();  // column c at v + c kPosteriorChunkRows
  const double* u = f.inverse_cholesky_t.data();
  const double* a = f.inverse_basis_cholesky_t.data();
  const double* w = f.whitened_basis_solved.data();
  for (Eigen::Index r0 = 0; r0 < rows; r0 += kPosteriorChunkRows) {
    // Column j of the chunk's kernel rows at kc + j rows, of its basis rows at hc + q rows.
    const double* kc = k.data() + r0;
    const double* hc = hb.data() + r0;
    ChunkLanes m;
    for (Eigen::Index j = 0; j < n; ++j) {
      const ChunkLanes kj = load_chunk(kc + j * rows);
      m.low += kj.low * f.alpha[j];
      m.high += kj.high * f.alpha[j];
    }
    for (Eigen::Index q = 0; q < p; ++q) {
      const ChunkLanes hq = load_chunk(hc + q * rows);
      m.low += hq.low * f.beta[q];
      m.high += hq.high * f.beta[q];
    }
    // v = U^T k, column by column of U (its nonzero part, rows 0 ... c), and |v|^2.
    ChunkLanes vv;
    for (Eigen::Index c = 0; c < n; ++c) {
      const double* uc = u + c * n;
      ChunkLanes vc;
      for (Eigen::Index j = 0; j <= c; ++j) {
        const ChunkLanes kj = load_chunk(kc + j * rows);
        vc.low += kj.low * uc[j];
        vc.high += kj.high * uc[j];
      }
      lanes::store(v + c * kPosteriorChunkRows, vc.low);
      lanes::store(v + c * kPosteriorChunkRows + kW, vc.high);
      vv.low += vc.low * vc.low;
      vv.high += vc.high * vc.high;
    }
    // z = A^T h - W^T v, one component at a time, and |z|^2.
    ChunkLanes zz;
    for (Eigen::Index col = 0; col < p; ++col) {
      const double* ac = a + col * p;
      const double* wc = w + col * n;
      ChunkLanes z;
      for (Eigen::Index q = 0; q < p; ++q) {
        const ChunkLanes hq = load_chunk(hc + q * rows);
        z.low += hq.low * ac[q];
        z.high += hq.high * ac[q];
      }
      for (Eigen::Index c = 0; c < n; ++c) {
        const ChunkLanes vc = load_chunk(v + c * kPosteriorChunkRows);
        z.low -= vc.low * wc[c];
        z.high -= vc.high * wc[c];
      }
      zz.low += z.low * z.low;
      zz.high += z.high * z.high;
    }
    const double sf2 = f.signal_variance;
    lanes::store(mean.data() + r0, m.low);
    lanes::store(mean.data() + r0 + kW, m.high);
    lanes::store(latent_variance.data() + r0, (sf2 - vv.low) + zz.low);
    lanes::store(latent_variance.data() + r0 + kW, (sf2 - vv.high) + zz.high);
  }
}

}  // namespace beltlab::rom
