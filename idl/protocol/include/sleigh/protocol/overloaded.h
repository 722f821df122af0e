// std::visit over an overload set of lambdas: a missing alternative is a compile error, not a
// runtime default.
//   std::visit(Overloaded{[](const KillRequest& r) {...}, [](const ListRequest&) {...}}, request);
#pragma once

namespace sleigh::protocol {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace sleigh::protocol
