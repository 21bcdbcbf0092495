// std::visit over a set of lambdas: std::visit(Overloaded{[](const Box&) {...}, ...}, shape).
#pragma once

namespace tudp {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

}  // namespace tudp
