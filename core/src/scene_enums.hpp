// Private: the spelling of every scene enum in scene files (shared by parser and printer).
#pragma once
#include <string_view>
#include <utility>
#include <vector>

#include "hydrofrac/core/scene/scene.hpp"

namespace hf::scene_detail {

template <class E>
using EnumTable = std::vector<std::pair<E, std::string_view>>;

template <class E>
const EnumTable<E>& enum_table();

template <>
inline const EnumTable<LatticeOrientation>& enum_table<LatticeOrientation>() {
  static const EnumTable<LatticeOrientation> t{{LatticeOrientation::rows, "rows"},
                                               {LatticeOrientation::columns, "columns"}};
  return t;
}
template <>
inline const EnumTable<DisorderKind>& enum_table<DisorderKind>() {
  static const EnumTable<DisorderKind> t{{DisorderKind::uniform, "uniform"},
                                         {DisorderKind::normal, "normal"},
                                         {DisorderKind::none, "none"}};
  return t;
}
template <>
inline const EnumTable<RelaxationScheme>& enum_table<RelaxationScheme>() {
  static const EnumTable<RelaxationScheme> t{{RelaxationScheme::sor, "sor"},
                                             {RelaxationScheme::cg, "cg"}};
  return t;
}
template <>
inline const EnumTable<BreakingMode>& enum_table<BreakingMode>() {
  static const EnumTable<BreakingMode> t{{BreakingMode::single, "single"},
                                         {BreakingMode::batch, "batch"}};
  return t;
}
template <>
inline const EnumTable<PressureOperator>& enum_table<PressureOperator>() {
  static const EnumTable<PressureOperator> t{{PressureOperator::conservative, "conservative"},
                                             {PressureOperator::node_k, "node-K"}};
  return t;
}
template <>
inline const EnumTable<PressureIntegrator>& enum_table<PressureIntegrator>() {
  static const EnumTable<PressureIntegrator> t{
      {PressureIntegrator::peaceman_rachford, "pr"},
      {PressureIntegrator::backward_euler, "be"},
      {PressureIntegrator::rannacher, "rannacher"}};
  return t;
}
template <>
inline const EnumTable<CoefficientUpdate>& enum_table<CoefficientUpdate>() {
  static const EnumTable<CoefficientUpdate> t{{CoefficientUpdate::lagged, "lagged"},
                                              {CoefficientUpdate::extrapolated, "extrapolated"}};
  return t;
}
template <>
inline const EnumTable<BoundaryType>& enum_table<BoundaryType>() {
  static const EnumTable<BoundaryType> t{{BoundaryType::no_flow, "no-flow"},
                                         {BoundaryType::dirichlet, "dirichlet"}};
  return t;
}
template <>
inline const EnumTable<SourceKind>& enum_table<SourceKind>() {
  static const EnumTable<SourceKind> t{{SourceKind::pressure_rate, "pressure-rate"},
                                       {SourceKind::volume_rate, "volume-rate"}};
  return t;
}
template <>
inline const EnumTable<LoadingMode>& enum_table<LoadingMode>() {
  static const EnumTable<LoadingMode> t{
      {LoadingMode::none, "none"},           {LoadingMode::extension, "extension"},
      {LoadingMode::compression, "compression"}, {LoadingMode::pure_shear, "pure-shear"},
      {LoadingMode::uniaxial, "uniaxial"},   {LoadingMode::servo, "servo"},
      {LoadingMode::velocity, "velocity"}};
  return t;
}

template <class E>
std::string_view enum_name(E e) {
  for (const auto& [v, n] : enum_table<E>())
    if (v == e) return n;
  return "?";
}

}  // namespace hf::scene_detail
