#include "tests/support/ipopt_qp.h"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpIpoptData.hpp>
#include <coin/IpTNLP.hpp>
#include <stdexcept>

namespace teleop::testing {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt's reading of "no bound" (its default nlp_upper_bound_inf is 1e19)
constexpr Number kNoBound = 2e19;

// constraints g(x) = [A_eq; A_in]·x with g_l = [b_eq; b_in], g_u = [b_eq; none]; dense Jacobian
// (row-major triplets), Hessian = the lower triangle of obj_factor·H
class QpTnlp : public Ipopt::TNLP {
 public:
  // a new problem; the same structure (sizes) lets Ipopt re-optimize without a fresh setup
  void Set(const QpProblem& p) {
    H_ = p.H;
    c_ = p.c;
    A_.resize(p.A_eq.rows() + p.A_in.rows(), p.H.rows());
    lower_.resize(A_.rows());
    upper_.resize(A_.rows());
    m_eq_ = static_cast<int>(p.A_eq.rows());
    const Index n = static_cast<Index>(H_.rows());
    if (p.A_eq.rows() > 0) A_.topRows(m_eq_) = p.A_eq;
    if (p.A_in.rows() > 0) A_.bottomRows(p.A_in.rows()) = p.A_in;
    lower_ << p.b_eq, p.b_in;
    upper_ << p.b_eq, Eigen::VectorXd::Constant(p.A_in.rows(), kNoBound);
    result_.x = Eigen::VectorXd::Zero(n);
    result_.mu = Eigen::VectorXd::Zero(m_eq_);
    result_.lambda = Eigen::VectorXd::Zero(p.A_in.rows());
  }

  const IpoptQpResult& result() const { return result_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(H_.rows());
    m = static_cast<Index>(A_.rows());
    nnz_jac_g = n * m;
    nnz_h_lag = n * (n + 1) / 2;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -kNoBound;
      x_u[i] = kNoBound;
    }
    for (Index j = 0; j < m; ++j) {
      g_l[j] = lower_(j);
      g_u[j] = upper_(j);
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda || !init_x) return false;
    for (Index i = 0; i < n; ++i) x[i] = 0.0;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    obj_value = 0.5 * xv.dot(H_ * xv) + c_.dot(xv);
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    const Eigen::Map<const Eigen::VectorXd> xv(x, n);
    Eigen::Map<Eigen::VectorXd>(grad_f, n) = H_ * xv + c_;
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    Eigen::Map<Eigen::VectorXd>(g, m) = A_ * Eigen::Map<const Eigen::VectorXd>(x, n);
    return true;
  }

  bool eval_jac_g(Index n, const Number*, bool, Index m, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    Index k = 0;
    for (Index j = 0; j < m; ++j) {
      for (Index i = 0; i < n; ++i, ++k) {
        if (values == nullptr) {
          iRow[k] = j;
          jCol[k] = i;
        } else {
          values[k] = A_(j, i);
        }
      }
    }
    return true;
  }

  bool eval_h(Index n, const Number*, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* iRow, Index* jCol, Number* values) override {
    Index k = 0;
    for (Index r = 0; r < n; ++r) {
      for (Index col = 0; col <= r; ++col, ++k) {
        if (values == nullptr) {
          iRow[k] = r;
          jCol[k] = col;
        } else {
          values[k] = obj_factor * H_(r, col);
        }
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*,
                         const Number*, Index m, const Number*, const Number* lambda, Number,
                         const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result_.solved = status == Ipopt::SUCCESS;
    result_.iterations = ip_data != nullptr ? ip_data->iter_count() : -1;
    result_.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    // Ipopt's Lagrangian is f + gᵀy, so ∇f = −Aᵀy: our multipliers are −y
    const Eigen::Map<const Eigen::VectorXd> y(lambda, m);
    result_.mu = -y.head(m_eq_);
    result_.lambda = -y.tail(m - m_eq_);
  }

 private:
  Eigen::MatrixXd H_;
  Eigen::VectorXd c_;
  Eigen::MatrixXd A_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
  int m_eq_{0};
  IpoptQpResult result_;
};

}  // namespace

struct IpoptQpSolver::Impl {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<QpTnlp> tnlp{new QpTnlp};
  bool solved_once{false};
  Eigen::Index n{0}, m_eq{0}, m_in{0};  // the structure of the last problem
};

IpoptQpSolver::IpoptQpSolver() : impl_(std::make_unique<Impl>()) {
  impl_->app = IpoptApplicationFactory();
  Ipopt::OptionsList& options = *impl_->app->Options();
  options.SetNumericValue("tol", 1e-10);
  options.SetIntegerValue("print_level", 0);
  options.SetStringValue("sb", "yes");
  options.SetStringValue("hessian_constant", "yes");
  options.SetStringValue("jac_c_constant", "yes");
  options.SetStringValue("jac_d_constant", "yes");
  options.SetStringValue("mu_strategy", "adaptive");
  options.SetNumericValue("bound_relax_factor", 0.0);
  if (impl_->app->Initialize() != Ipopt::Solve_Succeeded) {
    throw std::runtime_error("IpoptQpSolver: Ipopt failed to initialize");
  }
}

IpoptQpSolver::~IpoptQpSolver() = default;

IpoptQpResult IpoptQpSolver::Solve(const QpProblem& p) {
  Impl& impl = *impl_;
  const bool same_structure = impl.solved_once && p.H.rows() == impl.n &&
                              p.A_eq.rows() == impl.m_eq && p.A_in.rows() == impl.m_in;
  impl.tnlp->Set(p);
  const Ipopt::SmartPtr<Ipopt::TNLP> tnlp(GetRawPtr(impl.tnlp));
  const Ipopt::ApplicationReturnStatus status =
      same_structure ? impl.app->ReOptimizeTNLP(tnlp) : impl.app->OptimizeTNLP(tnlp);
  impl.solved_once = true;
  impl.n = p.H.rows();
  impl.m_eq = p.A_eq.rows();
  impl.m_in = p.A_in.rows();
  IpoptQpResult result = impl.tnlp->result();
  result.status = static_cast<int>(status);
  result.solved = result.solved && status == Ipopt::Solve_Succeeded;
  return result;
}

}  // namespace teleop::testing
