// HPassFixed at ranks 2–4 (nnmf_h_pass.h says why these are units of their own).
#include "pipeline/synergy/nnmf_h_pass_impl.h"

namespace msk {
namespace nnmf_detail {

template MSK_NNMF_H_PASS_FIXED(2);
template MSK_NNMF_H_PASS_FIXED(3);
template MSK_NNMF_H_PASS_FIXED(4);

}  // namespace nnmf_detail
}  // namespace msk
