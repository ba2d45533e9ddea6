#pragma once
/// A DWA critic written outside the library (docs/dwa.md, "Writing a critic").
///
/// Any type with
///   void score(const CriticBatch& batch, const CriticContext& c, std::span<double> raw)
/// (raw[i] = candidate i's raw score, higher = better) and, optionally,
///   void prepare(const CriticContext& c)
/// (once per cycle, before score) becomes a UserCritic with a name, a weight and
/// whether its raw score can be negative. The planner calls it once per cycle for the
/// whole batch (one type-erased call each for prepare and score, none per sample),
/// normalises the raw scores like a built-in critic's (DwaOptions::normalisation over
/// the admissible samples; a signed critic is shifted by its minimum under the sum
/// normalisation) and adds weight * normalised to every candidate's total.
/// DwaPlanner::add_critic() adds one to a planner's (traditional or improved) set.
#include <concepts>
#include <memory>
#include <span>
#include <string>
#include <utility>

#include "chargenav/local/critics.hpp"

namespace chargenav {

/// What UserCritic requires of a critic type.
template <class C>
concept BatchCriticFunction = std::copy_constructible<C> &&
    requires(C& c, const CriticBatch& b, const CriticContext& cc, std::span<double> raw) { c.score(b, cc, raw); };

/// A type-erased user critic (a value type: a copy copies the critic, so a copied
/// planner shares no critic state).
class UserCritic {
 public:
  struct Options {
    std::string name;       ///< shown in errors and DwaResult; must be non-empty
    double weight = 1.0;    ///< >= 0 and finite (DwaPlanner::add_critic checks)
    bool is_signed = false; ///< the raw score can be negative
  };

  template <BatchCriticFunction C>
  UserCritic(Options options, C critic)
      : options_(std::move(options)), impl_(std::make_unique<Model<C>>(std::move(critic))) {}
  UserCritic(const UserCritic& o) : options_(o.options_), impl_(o.impl_ ? o.impl_->clone() : nullptr) {}
  UserCritic& operator=(const UserCritic& o) {
    if (this != &o) {
      options_ = o.options_;
      impl_ = o.impl_ ? o.impl_->clone() : nullptr;
    }
    return *this;
  }
  UserCritic(UserCritic&&) noexcept = default;
  UserCritic& operator=(UserCritic&&) noexcept = default;
  ~UserCritic() = default;

  const std::string& name() const noexcept { return options_.name; }
  double weight() const noexcept { return options_.weight; }
  bool is_signed() const noexcept { return options_.is_signed; }

  /// Once per cycle, before score().
  void prepare(const CriticContext& c) { impl_->prepare(c); }
  /// raw.size() == batch.size(); raw arrives zeroed.
  void score(const CriticBatch& batch, const CriticContext& c, std::span<double> raw) { impl_->score(batch, c, raw); }

 private:
  struct Concept {
    virtual ~Concept() = default;
    virtual void prepare(const CriticContext& c) = 0;
    virtual void score(const CriticBatch& batch, const CriticContext& c, std::span<double> raw) = 0;
    virtual std::unique_ptr<Concept> clone() const = 0;
  };
  template <class C>
  struct Model final : Concept {
    explicit Model(C c) : critic(std::move(c)) {}
    void prepare(const CriticContext& c) override {
      if constexpr (requires { critic.prepare(c); }) critic.prepare(c);
    }
    void score(const CriticBatch& batch, const CriticContext& c, std::span<double> raw) override {
      critic.score(batch, c, raw);
    }
    std::unique_ptr<Concept> clone() const override { return std::make_unique<Model>(critic); }
    C critic;
  };
  Options options_;
  std::unique_ptr<Concept> impl_;
};

}  // namespace chargenav
