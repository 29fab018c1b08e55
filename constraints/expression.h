// Compiled expressions of the constraint DSL: flat postfix programs of the e-state σ (and,
// for direct evaluation, of the control u), evaluated for any scalar type T — double,
// ccert::reachability::Interval, ceres::Jet — without allocating. Programs are produced by
// constraints/constraint_set.h; this header only runs them. Standard library only: it must
// not name Interval, Ceres or any other third-party type (they plug in through the concepts
// below).
#pragma once

#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

namespace ccert::constraints {

/// Tri-state truth: a point evaluation is kTrue or kFalse; a set-valued evaluation
/// (Interval) answers kUnknown when the set straddles the decision.
enum class Truth : std::uint8_t { kFalse, kTrue, kUnknown };

/// Returns "false", "true" or "unknown".
const char* TruthName(Truth truth);

/// The e-state σ at one instant as flat arrays of T (no ownership): q [rad or m],
/// q̇ [rad/s], q̈ [rad/s²] (num_joints each), the distance d_AB [m] of every pair and its
/// row J_AB [m/rad] (row-major, jab[p * num_joints + i]).
template <typename T>
struct EStateView {
  std::span<const T> q, qd, qdd;
  std::span<const T> distance;
  std::span<const T> jab;
};

/// A scalar type whose values are sets (intervals): it exposes its bounds and can be
/// built from them. Every operation must enclose the real result (outward rounding).
template <typename T>
concept SetScalar = requires(const T& x, double d) {
  { x.lower() } -> std::convertible_to<double>;
  { x.upper() } -> std::convertible_to<double>;
  T(d, d);
  { pow(x, 2) } -> std::convertible_to<T>;  // integer power, found by ADL
};

/// The real value of a point scalar: a double itself, or the value part `a` of a
/// ceres::Jet (any type with a double member `a`).
template <typename T>
double PointValue(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(x);
  } else {
    return x.a;
  }
}

/// Operations of the bytecode. Loads push one value, unary ops replace the top, binary
/// ops pop two and push one.
enum class OpCode : std::uint8_t {
  kConst,     // push value
  kQ,         // push q[a]
  kQd,        // push q̇[a]
  kQdd,       // push q̈[a]
  kU,         // push u[a] (direct evaluation only; lowered programs never contain it)
  kDistance,  // push d of pair a
  kJab,       // push J_AB[pair a][joint b]
  kLoopVar,   // push the min_over variable in slot a
  kAdd,
  kSub,
  kMul,
  kDiv,
  kNeg,
  kPow,   // top ^ a (a is a non-zero integer exponent)
  kSqrt,  // sqrt(max(top, 0)): negative arguments give 0
  kAbs,
  kFloor,
  kCeil,
  kMin,
  kMax,
  kEqualForms,  // pops two forms of one real function (the prelude writes it, where each form
                // encloses best in another region): their intersection for set scalars, the
                // first form otherwise. Never bound from a case's text.
  kMinOver,     // pops lo, hi; pushes min over integers m in [ceil(lo), floor(hi)] of program a
                // with m in slot b; +inf for an empty range. At most `value` + 1 terms.
  kStore,       // copies the top into the program's temporary a (the stack is unchanged)
  kLoad,        // pushes the program's temporary a, stored earlier in the same evaluation
};

struct Instruction {
  OpCode op = OpCode::kConst;
  std::int32_t a = 0;
  std::int32_t b = 0;
  double value = 0.0;
};

/// A program is a slice [begin, begin + size) of a ProgramStore's code; max_depth is the
/// evaluation stack it needs (at most kMaxStackDepth).
struct ProgramRef {
  std::int32_t begin = 0;
  std::int32_t size = 0;
  std::int32_t max_depth = 0;
};

inline constexpr int kMaxStackDepth = 64;  // compile-time checked for every program
inline constexpr int kMaxLoopSlots = 8;    // nested min_over depth
/// Temporaries per program (one evaluation of it; a min_over body is its own program): a
/// sub-expression written several times (a `let` read twice) is computed once, stored, and
/// loaded again. The program is straight-line code, so the store always runs first.
inline constexpr int kMaxTemporaries = 16;
/// Under set-valued evaluation, a min_over whose integer range (over the whole box) holds
/// more terms than this evaluates its body once with the variable as an interval hull.
inline constexpr int kMaxSetMinOverTerms = 16;

/// Owner of the bytecode of many programs (all programs of a ConstraintSet).
struct ProgramStore {
  std::vector<Instruction> code;
  std::vector<ProgramRef> programs;  // min_over bodies are referenced by index
};

namespace internal {

template <typename T>
T IntegerPower(const T& x, int n) {
  if constexpr (SetScalar<T>) {
    return pow(x, n);
  } else {
    // Repeated multiplication, the same sequence the interval power encloses.
    const int m = n < 0 ? -n : n;
    T r = x;
    for (int k = 1; k < m; ++k) r = r * x;
    if (n < 0) return T(1.0) / r;
    return r;
  }
}

// Two enclosures of one real function: a set scalar that can intersect them
// (IntersectForms, found by ADL) does; any other scalar keeps the first.
template <typename T>
T EqualForms(const T& first, const T& second) {
  if constexpr (requires { IntersectForms(first, second); }) {
    return IntersectForms(first, second);
  } else {
    return first;
  }
}

template <typename T>
T ClampedSqrt(const T& x) {
  using std::sqrt;
  if constexpr (SetScalar<T>) {
    return sqrt(x);  // the interval sqrt clamps its domain to [0, ∞)
  } else {
    if (!(PointValue(x) > 0.0)) return T(0.0);
    return sqrt(x);
  }
}

// A slot of the evaluation stack or of the min_over variables, left uninitialised: a set
// scalar (IntervalJet) is ~150 bytes and a program uses a few of the 64 slots, so
// default-constructing them all took longer than the evaluation. A slot's value is
// constructed when it is pushed or set; the scalars hold no resources, so it is never
// destroyed.
template <typename T>
union Slot {
  Slot() {}
  ~Slot() {}
  T value;
};

// Writes a slot: constructs it the first time, assigns afterwards. Scalars that hold
// resources (reachability's exact forms hold GMP numbers) are destroyed by the owner of the
// slots (EvaluateAt's stack, MinOver's loop variable) through `live`; the others never are.
template <typename T>
void PutSlot(Slot<T>* slot, bool* live, const T& v) {
  if constexpr (std::is_trivially_destructible_v<T>) {
    std::construct_at(&slot->value, v);
  } else if (*live) {
    slot->value = v;
  } else {
    std::construct_at(&slot->value, v);
    *live = true;
  }
}

// Pushes v onto an evaluation stack whose slots up to *live_top are constructed.
template <typename T>
void PushSlot(Slot<T>* stack, int* top, int* live_top, const T& v) {
  ++*top;
  bool live = *top <= *live_top;
  PutSlot(&stack[*top], &live, v);
  if (live && *top > *live_top) *live_top = *top;
}

// A min_over's variable slot for the duration of one MinOver.
template <typename T>
struct LoopVariable {
  explicit LoopVariable(Slot<T>* s) : slot(s) {}
  Slot<T>* slot;
  bool live = false;
  void Set(const T& v) { PutSlot(slot, &live, v); }
  LoopVariable(const LoopVariable&) = delete;
  LoopVariable& operator=(const LoopVariable&) = delete;
  ~LoopVariable() {
    if constexpr (!std::is_trivially_destructible_v<T>)
      if (live) std::destroy_at(&slot->value);
  }
};

// A set scalar that tracks more than bounds (T::kTracksForms): a min_over with point bounds
// is folded by T's own fmin term by term, which keeps what T tracks.
template <typename T>
concept FormScalar = SetScalar<T> && requires {
  T::kTracksForms;
};

template <typename T>
T EvaluateAt(const ProgramStore& store, const ProgramRef& program, const EStateView<T>& sigma,
             std::span<const T> u, Slot<T>* loop_vars);

template <typename T>
T MinOver(const ProgramStore& store, const Instruction& ins, const T& lo, const T& hi,
          const EStateView<T>& sigma, std::span<const T> u, Slot<T>* loop_vars) {
  const ProgramRef& body = store.programs[static_cast<size_t>(ins.a)];
  const int slot = ins.b;
  const long max_terms = static_cast<long>(ins.value) + 1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  LoopVariable<T> var(&loop_vars[slot]);
  if constexpr (FormScalar<T>) {
    if (lo.lower() == lo.upper() && hi.lower() == hi.upper()) {
      const double first = std::ceil(lo.lower()), last = std::floor(hi.lower());
      if (!(first <= last)) return T(kInf, kInf);
      if (last - first + 1 <= kMaxSetMinOverTerms) {
        var.Set(T(first, first));
        T best = EvaluateAt(store, body, sigma, u, loop_vars);
        for (double m = first + 1.0; m <= last; m += 1.0) {
          var.Set(T(m, m));
          best = fmin(best, EvaluateAt(store, body, sigma, u, loop_vars));
        }
        return best;
      }
    }
  }
  if constexpr (SetScalar<T>) {
    // Every point σ of the box has its range [ceil(lo(σ)), floor(hi(σ))] inside the union
    // U and containing the intersection I (when I is not empty).
    const double u_lo = std::ceil(lo.lower()), u_hi = std::floor(hi.upper());
    const double i_lo = std::ceil(lo.upper()), i_hi = std::floor(hi.lower());
    if (!(u_lo <= u_hi)) return T(kInf, kInf);  // empty for every σ
    double lower = kInf, upper = kInf;
    if (u_hi - u_lo + 1 <= kMaxSetMinOverTerms) {
      for (double m = u_lo; m <= u_hi; m += 1.0) {
        var.Set(T(m, m));
        const T v = EvaluateAt(store, body, sigma, u, loop_vars);
        lower = std::fmin(lower, v.lower());
        if (m >= i_lo && m <= i_hi) upper = std::fmin(upper, v.upper());
      }
      // A range of at least one integer width is never empty: the minimum is at most the
      // largest term over U.
      if (i_lo > i_hi && ins.value >= 1.0) {
        upper = -kInf;
        for (double m = u_lo; m <= u_hi; m += 1.0) {
          var.Set(T(m, m));
          upper = std::fmax(upper, EvaluateAt(store, body, sigma, u, loop_vars).upper());
        }
      }
    } else {
      var.Set(T(u_lo, u_hi));
      const T hull = EvaluateAt(store, body, sigma, u, loop_vars);
      lower = hull.lower();
      if (ins.value >= 1.0) upper = hull.upper();
      if (i_lo <= i_hi && i_hi - i_lo + 1 <= kMaxSetMinOverTerms) {
        for (double m = i_lo; m <= i_hi; m += 1.0) {
          var.Set(T(m, m));
          upper = std::fmin(upper, EvaluateAt(store, body, sigma, u, loop_vars).upper());
        }
      }
    }
    return T(lower, upper);
  } else {
    const double first = std::ceil(PointValue(lo));
    const double last = std::floor(PointValue(hi));
    T best(kInf);
    bool have = false;
    long count = 0;
    for (double m = first; m <= last && count < max_terms; m += 1.0, ++count) {
      var.Set(T(m));
      const T v = EvaluateAt(store, body, sigma, u, loop_vars);
      if (!have || PointValue(v) < PointValue(best)) {
        best = v;
        have = true;
      }
    }
    return best;
  }
}

template <typename T>
T EvaluateAt(const ProgramStore& store, const ProgramRef& program, const EStateView<T>& sigma,
             std::span<const T> u, Slot<T>* loop_vars) {
  using std::abs;
  using std::ceil;
  using std::floor;
  using std::fmax;
  using std::fmin;
  Slot<T> stack[kMaxStackDepth];
  int top = -1;
  int live_top = -1;  // slots 0 … live_top are constructed (used only for T with resources)
  Slot<T> temporaries[kMaxTemporaries];
  bool temporary_live[kMaxTemporaries] = {};  // constructed (used only for T with resources)
  const size_t n = sigma.q.size();
  const Instruction* code = store.code.data() + program.begin;
  for (std::int32_t k = 0; k < program.size; ++k) {
    const Instruction& ins = code[k];
    switch (ins.op) {
      case OpCode::kConst:
        PushSlot(stack, &top, &live_top, T(ins.value));
        break;
      case OpCode::kQ:
        PushSlot(stack, &top, &live_top, sigma.q[static_cast<size_t>(ins.a)]);
        break;
      case OpCode::kQd:
        PushSlot(stack, &top, &live_top, sigma.qd[static_cast<size_t>(ins.a)]);
        break;
      case OpCode::kQdd:
        PushSlot(stack, &top, &live_top, sigma.qdd[static_cast<size_t>(ins.a)]);
        break;
      case OpCode::kU:
        PushSlot(stack, &top, &live_top, u[static_cast<size_t>(ins.a)]);
        break;
      case OpCode::kDistance:
        PushSlot(stack, &top, &live_top, sigma.distance[static_cast<size_t>(ins.a)]);
        break;
      case OpCode::kJab:
        PushSlot(stack, &top, &live_top,
                 sigma.jab[static_cast<size_t>(ins.a) * n + static_cast<size_t>(ins.b)]);
        break;
      case OpCode::kLoopVar:
        PushSlot(stack, &top, &live_top, loop_vars[ins.a].value);
        break;
      case OpCode::kAdd:
        stack[top - 1].value = stack[top - 1].value + stack[top].value;
        --top;
        break;
      case OpCode::kSub:
        stack[top - 1].value = stack[top - 1].value - stack[top].value;
        --top;
        break;
      case OpCode::kMul:
        stack[top - 1].value = stack[top - 1].value * stack[top].value;
        --top;
        break;
      case OpCode::kDiv:
        stack[top - 1].value = stack[top - 1].value / stack[top].value;
        --top;
        break;
      case OpCode::kNeg:
        stack[top].value = -stack[top].value;
        break;
      case OpCode::kPow:
        stack[top].value = IntegerPower(stack[top].value, ins.a);
        break;
      case OpCode::kSqrt:
        stack[top].value = ClampedSqrt(stack[top].value);
        break;
      case OpCode::kAbs:
        stack[top].value = abs(stack[top].value);
        break;
      case OpCode::kFloor:
        stack[top].value = floor(stack[top].value);
        break;
      case OpCode::kCeil:
        stack[top].value = ceil(stack[top].value);
        break;
      case OpCode::kMin:
        stack[top - 1].value = fmin(stack[top - 1].value, stack[top].value);
        --top;
        break;
      case OpCode::kMax:
        stack[top - 1].value = fmax(stack[top - 1].value, stack[top].value);
        --top;
        break;
      case OpCode::kEqualForms:
        stack[top - 1].value = EqualForms(stack[top - 1].value, stack[top].value);
        --top;
        break;
      case OpCode::kMinOver:
        stack[top - 1].value =
            MinOver(store, ins, stack[top - 1].value, stack[top].value, sigma, u, loop_vars);
        --top;
        break;
      case OpCode::kStore:
        PutSlot(&temporaries[ins.a], &temporary_live[ins.a], stack[top].value);
        break;
      case OpCode::kLoad:
        PushSlot(stack, &top, &live_top, temporaries[ins.a].value);
        break;
    }
  }
  if constexpr (!std::is_trivially_destructible_v<T>) {
    for (int i = 0; i < kMaxTemporaries; ++i)
      if (temporary_live[i]) std::destroy_at(&temporaries[i].value);
  }
  if constexpr (std::is_trivially_destructible_v<T>) {
    return stack[0].value;
  } else {
    T result = stack[0].value;
    for (int i = 0; i <= live_top; ++i) std::destroy_at(&stack[i].value);
    return result;
  }
}

}  // namespace internal

/// Evaluates `program` of `store` at σ (and u, when the program reads it; empty otherwise).
/// Exact up to the floating-point semantics of T: for double, IEEE arithmetic; for a
/// SetScalar, an enclosure of every value the program takes over the box σ (sound as long
/// as T's operations are). Does not allocate. Precondition: the program was compiled for
/// σ's dimensions.
template <typename T>
T Evaluate(const ProgramStore& store, const ProgramRef& program, const EStateView<T>& sigma,
           std::span<const T> u = {}) {
  internal::Slot<T> loop_vars[kMaxLoopSlots];
  return internal::EvaluateAt(store, program, sigma, u, loop_vars);
}

}  // namespace ccert::constraints
