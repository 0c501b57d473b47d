/**
 * \file property.h
 * \brief Per-element data attached to a mesh: named, typed arrays that follow its elements.
 *
 * A SimplexMesh owns three PropertyContainers, for its vertices, faces and darts. Each container
 * holds any number of named arrays of any (non-bool) value type, all of the same length: the
 * element capacity (dead slots included). The mesh keeps every array in step with its elements:
 *  - a new element (or a recycled dead slot) gets the array's default value;
 *  - compact() moves every value with its element;
 *  - subdivide() and the builders that derive one mesh from another carry the values of the parent
 *    element where one exists (documented with each function), the default elsewhere.
 * Code that keeps data per element therefore never resizes or remaps anything by hand.
 *
 * Handles (Property<Handle, T>) point into the container of the mesh that made them. They stay
 * valid while that mesh object lives, through any number of operators; a copy of the mesh has its
 * own arrays, and handles to them are obtained again by name. Values are stored in a std::vector,
 * so flat loops can use vector() / data() (re-read after an operator: the storage may move).
 *
 * Modelled on the property containers of pmp-library and Surface_mesh (one type-erased array per
 * property, handles that wrap the array) with names in the "v:", "f:", "d:" style.
 */
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

namespace pcl_simplex {

/** \brief A type-erased property array: what a container needs to keep it in step. */
class BasePropertyArray
{
public:
  explicit BasePropertyArray(std::string name) : name_(std::move(name)) {}
  virtual ~BasePropertyArray() = default;
  BasePropertyArray(const BasePropertyArray&) = default;
  BasePropertyArray& operator=(const BasePropertyArray&) = default;

  const std::string& name() const { return name_; }
  /** \brief Number of slots. */
  virtual std::size_t size() const = 0;
  /** \brief Grow or shrink to n slots; new slots hold the default value. */
  virtual void resize(std::size_t n) = 0;
  /** \brief Set slot i back to the default value. */
  virtual void reset(std::size_t i) = 0;
  /** \brief Slot `to` takes the value of slot `from`. */
  virtual void copy(std::size_t from, std::size_t to) = 0;
  /** \brief Renumber: new slot old_to_new[i] takes the value of old slot i (entries equal to
    *  new_size or more are dropped); the array then has new_size slots. */
  virtual void remap(const std::vector<std::uint32_t>& old_to_new, std::size_t new_size) = 0;
  /** \brief Slot i of this array takes slot j of other (same name and type). */
  virtual void copyFrom(const BasePropertyArray& other, std::size_t j, std::size_t i) = 0;
  /** \brief A deep copy. */
  virtual std::unique_ptr<BasePropertyArray> clone() const = 0;
  /** \brief An array of the same name, type and default, with n default slots. */
  virtual std::unique_ptr<BasePropertyArray> cloneEmpty(std::size_t n) const = 0;
  /** \brief Type of the values. */
  virtual const std::type_info& type() const = 0;

private:
  std::string name_;
};

/** \brief The values of one property, with its default. */
template <class T>
class PropertyArray final : public BasePropertyArray
{
  static_assert(!std::is_same<T, bool>::value, "use std::uint8_t: std::vector<bool> has no element references");

public:
  PropertyArray(std::string name, T default_value, std::size_t n = 0)
  : BasePropertyArray(std::move(name)), default_(std::move(default_value)), data_(n, default_)
  {}

  std::size_t size() const override { return data_.size(); }
  void resize(std::size_t n) override { data_.resize(n, default_); }
  void reset(std::size_t i) override { data_[i] = default_; }
  void copy(std::size_t from, std::size_t to) override { data_[to] = data_[from]; }
  void remap(const std::vector<std::uint32_t>& old_to_new, std::size_t new_size) override
  {
    std::vector<T> out(new_size, default_);
    const std::size_t n = std::min(old_to_new.size(), data_.size());
    for (std::size_t i = 0; i < n; ++i)
      if (old_to_new[i] < new_size)
        out[old_to_new[i]] = std::move(data_[i]);
    data_ = std::move(out);
  }
  void copyFrom(const BasePropertyArray& other, std::size_t j, std::size_t i) override
  {
    data_[i] = static_cast<const PropertyArray<T>&>(other).data_[j];
  }
  std::unique_ptr<BasePropertyArray> clone() const override { return std::make_unique<PropertyArray<T>>(*this); }
  std::unique_ptr<BasePropertyArray> cloneEmpty(std::size_t n) const override
  {
    return std::make_unique<PropertyArray<T>>(name(), default_, n);
  }
  const std::type_info& type() const override { return typeid(T); }

  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  std::vector<T>& vector() { return data_; }
  const std::vector<T>& vector() const { return data_; }
  const T& defaultValue() const { return default_; }

private:
  T default_;
  std::vector<T> data_;
};

/** \brief A typed handle to one property array, indexed by the mesh's element handles. */
template <class Handle, class T>
class Property
{
public:
  Property() = default;
  explicit Property(PropertyArray<T>* array) : array_(array) {}

  /** \brief True when the handle refers to an array. */
  explicit operator bool() const { return array_ != nullptr; }
  T& operator[](Handle h) const { return (*array_)[h.idx()]; }
  /** \brief The flat storage, indexed by element slot (dead slots included). */
  std::vector<T>& vector() const { return array_->vector(); }
  T* data() const { return array_->vector().data(); }
  const std::string& name() const { return array_->name(); }
  const T& defaultValue() const { return array_->defaultValue(); }
  /** \brief Every slot back to the default. */
  void resetAll() const
  {
    auto& v = array_->vector();
    std::fill(v.begin(), v.end(), array_->defaultValue());
  }
  PropertyArray<T>* array() const { return array_; }
  friend bool operator==(const Property& a, const Property& b) { return a.array_ == b.array_; }
  friend bool operator!=(const Property& a, const Property& b) { return a.array_ != b.array_; }

private:
  PropertyArray<T>* array_ = nullptr;
};

/** \brief The named arrays of one element kind, all of the same size. Copies are deep. */
class PropertyContainer
{
public:
  PropertyContainer() = default;
  PropertyContainer(const PropertyContainer& other) : size_(other.size_)
  {
    arrays_.reserve(other.arrays_.size());
    for (const auto& a : other.arrays_)
      arrays_.push_back(a->clone());
  }
  PropertyContainer& operator=(const PropertyContainer& other)
  {
    if (this != &other) {
      PropertyContainer copy(other);
      *this = std::move(copy);
    }
    return *this;
  }
  PropertyContainer(PropertyContainer&&) noexcept = default;
  PropertyContainer& operator=(PropertyContainer&&) noexcept = default;

  /** \brief Number of slots of every array. */
  std::size_t size() const { return size_; }
  /** \brief Number of arrays. */
  std::size_t count() const { return arrays_.size(); }
  /** \brief Names of the arrays, in creation order. */
  std::vector<std::string> names() const
  {
    std::vector<std::string> out;
    for (const auto& a : arrays_)
      out.push_back(a->name());
    return out;
  }
  /** \brief The array called name, or nullptr. */
  BasePropertyArray* find(const std::string& name) const
  {
    for (const auto& a : arrays_)
      if (a->name() == name)
        return a.get();
    return nullptr;
  }
  /** \brief The array called name with values of type T, or nullptr (also for another type). */
  template <class T>
  PropertyArray<T>* get(const std::string& name) const
  {
    BasePropertyArray* a = find(name);
    return a != nullptr && a->type() == typeid(T) ? static_cast<PropertyArray<T>*>(a) : nullptr;
  }
  /** \brief A new array of size() default slots. \return nullptr when the name is taken. */
  template <class T>
  PropertyArray<T>* add(const std::string& name, const T& default_value)
  {
    if (find(name) != nullptr)
      return nullptr;
    auto array = std::make_unique<PropertyArray<T>>(name, default_value, size_);
    PropertyArray<T>* raw = array.get();
    arrays_.push_back(std::move(array));
    return raw;
  }
  /** \brief Remove the array (handles to it become invalid). \return false when it is not here. */
  bool remove(const BasePropertyArray* array)
  {
    for (auto it = arrays_.begin(); it != arrays_.end(); ++it)
      if (it->get() == array) {
        arrays_.erase(it);
        return true;
      }
    return false;
  }
  void resize(std::size_t n)
  {
    for (auto& a : arrays_)
      a->resize(n);
    size_ = n;
  }
  void reset(std::size_t i)
  {
    for (auto& a : arrays_)
      a->reset(i);
  }
  void copy(std::size_t from, std::size_t to)
  {
    for (auto& a : arrays_)
      a->copy(from, to);
  }
  void remap(const std::vector<std::uint32_t>& old_to_new, std::size_t new_size)
  {
    for (auto& a : arrays_)
      a->remap(old_to_new, new_size);
    size_ = new_size;
  }
  /** \brief The same arrays (names, types, defaults) with n default slots: what a derived mesh
    *  starts from before carrying values over with copyFrom(). */
  PropertyContainer cloneEmpty(std::size_t n) const
  {
    PropertyContainer out;
    out.size_ = n;
    for (const auto& a : arrays_)
      out.arrays_.push_back(a->cloneEmpty(n));
    return out;
  }
  /** \brief Slot i of every array takes slot j of the same array of other, which must have been
    *  made by cloneEmpty() of this container's source (same arrays in the same order). */
  void copyFrom(const PropertyContainer& other, std::size_t j, std::size_t i)
  {
    for (std::size_t k = 0; k < arrays_.size(); ++k)
      arrays_[k]->copyFrom(*other.arrays_[k], j, i);
  }

private:
  std::vector<std::unique_ptr<BasePropertyArray>> arrays_;
  std::size_t size_ = 0;
};

} // namespace pcl_simplex
