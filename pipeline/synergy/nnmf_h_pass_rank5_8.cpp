// HPassFixed at ranks 5–8 (nnmf_h_pass.h says why these are units of their own).
#include "pipeline/synergy/nnmf_h_pass_impl.h"

namespace msk {
namespace nnmf_detail {

template MSK_NNMF_H_PASS_FIXED(5);
template MSK_NNMF_H_PASS_FIXED(6);
template MSK_NNMF_H_PASS_FIXED(7);
template MSK_NNMF_H_PASS_FIXED(8);

}  // namespace nnmf_detail
}  // namespace msk
