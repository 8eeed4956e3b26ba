#pragma once
// Compile-time lists of types, and the product of the slots' lists that the registry compiles.
#include <type_traits>

namespace mcdem::model {

template <class... Types> struct TypeList {};

template <class... Lists> struct Concat;
template <> struct Concat<> { using type = TypeList<>; };
template <class... A> struct Concat<TypeList<A...>> { using type = TypeList<A...>; };
template <class... A, class... B, class... Rest>
struct Concat<TypeList<A...>, TypeList<B...>, Rest...> {
  using type = typename Concat<TypeList<A..., B...>, Rest...>::type;
};

// Every Make<one of each list> whose `valid` holds, in the lists' order.
template <template <class...> class Make, class Chosen, class... Lists> struct ValidProduct;
template <template <class...> class Make, class... Chosen>
struct ValidProduct<Make, TypeList<Chosen...>> {
  using type = std::conditional_t<Make<Chosen...>::valid, TypeList<Make<Chosen...>>, TypeList<>>;
};
template <template <class...> class Make, class... Chosen, class... Options, class... Rest>
struct ValidProduct<Make, TypeList<Chosen...>, TypeList<Options...>, Rest...> {
  using type = typename Concat<
      typename ValidProduct<Make, TypeList<Chosen..., Options>, Rest...>::type...>::type;
};

} // namespace mcdem::model
