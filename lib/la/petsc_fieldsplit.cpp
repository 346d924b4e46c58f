#include "la/petsc_fieldsplit.hpp"

#include "base/parallel.hpp"

namespace fracfsi::la_detail {

std::vector<std::pair<std::string, std::string>> fieldsplit_default_options() {
  return {{"-pc_fieldsplit_schur_fact_type", "upper"},
          {"-fieldsplit_u_ksp_type", "preonly"},
          {"-fieldsplit_u_pc_type", "hypre"},
          {"-fieldsplit_u_pc_hypre_type", "boomeramg"},
          {"-fieldsplit_u_pc_hypre_boomeramg_strong_threshold", "0.5"},
          {"-fieldsplit_p_ksp_type", "preonly"},
          {"-fieldsplit_p_pc_type", "hypre"},
          {"-fieldsplit_p_pc_hypre_type", "boomeramg"},
          {"-fieldsplit_p_pc_hypre_boomeramg_strong_threshold", "0.5"}};
}

#ifdef FRACFSI_HAVE_PETSC

namespace {
bool given(const std::string& name) {
  PetscBool set = PETSC_FALSE;
  PetscOptionsHasName(nullptr, nullptr, name.c_str(), &set);
  return set == PETSC_TRUE;
}
}  // namespace

// A split's hypre sub-options only while its PC is hypre (a command-line -fieldsplit_u_pc_type
// gamg would leave them unused, and petsc_finalize names unused options as typos).
static bool applies(const std::string& name) {
  for (const char* split : {"-fieldsplit_u_", "-fieldsplit_p_"}) {
    const std::string pre = split;
    if (name.rfind(pre + "pc_hypre_", 0) != 0) continue;
    char type[64] = "";
    PetscBool set = PETSC_FALSE;
    PetscOptionsGetString(nullptr, nullptr, (pre + "pc_type").c_str(), type, sizeof type, &set);
    return !set || std::string(type) == "hypre";
  }
  return true;
}

std::string fieldsplit_options_text() {
  petsc_initialize();  // the command line's options database
  std::string s = "-ksp_type gmres -ksp_pc_side right -pc_type fieldsplit -pc_fieldsplit_type schur "
                  "-pc_fieldsplit_schur_precondition user";
  for (const auto& [k, v] : fieldsplit_default_options()) {
    if (applies(k)) s += " " + k + " " + (given(k) ? std::string("(given)") : v);
  }
  return s;
}

PetscErrorCode configure_fieldsplit(KSP ksp, PetscInt bs, Mat Sp, PetscInt restart, IS isu, IS isp) {
  PetscFunctionBeginUser;
  for (const auto& [k, v] : fieldsplit_default_options())
    if (!given(k) && applies(k)) PetscCall(PetscOptionsSetValue(nullptr, k.c_str(), v.c_str()));
  PetscCall(KSPSetType(ksp, KSPGMRES));
  PetscCall(KSPGMRESSetRestart(ksp, restart));
  PetscCall(KSPSetPCSide(ksp, PC_RIGHT));
  PC pc;
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCFIELDSPLIT));
  if (isu && isp) {
    PetscCall(PCFieldSplitSetIS(pc, "u", isu));
    PetscCall(PCFieldSplitSetIS(pc, "p", isp));
  } else {
    PetscCall(PCFieldSplitSetBlockSize(pc, bs));
    std::vector<PetscInt> u(static_cast<std::size_t>(bs - 1));
    for (PetscInt i = 0; i + 1 < bs; ++i) u[static_cast<std::size_t>(i)] = i;
    const PetscInt p = bs - 1;
    PetscCall(PCFieldSplitSetFields(pc, "u", bs - 1, u.data(), u.data()));
    PetscCall(PCFieldSplitSetFields(pc, "p", 1, &p, &p));
  }
  PetscCall(PCFieldSplitSetType(pc, PC_COMPOSITE_SCHUR));
  PetscCall(PCFieldSplitSetSchurFactType(pc, PC_FIELDSPLIT_SCHUR_FACT_UPPER));
  PetscCall(PCFieldSplitSetSchurPre(pc, PC_FIELDSPLIT_SCHUR_PRE_USER, Sp));
  PetscCall(KSPSetFromOptions(ksp));
  PetscFunctionReturn(0);
}

#else

std::string fieldsplit_options_text() { return ""; }

#endif

}  // namespace fracfsi::la_detail
