#pragma once
// The two-sided 95 % quantile of the standard normal distribution, Phi^-1(0.975): the half-width
// of every 95 % interval of the reduced model, the designer and their validations, in standard
// deviations.
namespace beltlab {
inline constexpr double kZ95 = 1.959963984540054;
}  // namespace beltlab
