// The instances of one server in a fixed order (spawn order), with unique ids. Stepping and
// publishing follow this order, so a run is repeatable.
#pragma once

#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "sleigh/server/instance.h"

namespace sleigh::server {

// Throws CommandError(INVALID_PARAMETER) unless id is 1..63 characters of [A-Za-z0-9_.-]
// (the IDL bound; safe in CSV, JSON and shell arguments).
void ValidateId(const std::string& id);

class Fleet {
 public:
  Instance* Find(const std::string& id);
  const Instance* Find(const std::string& id) const;
  // Adds an instance whose id is not in the fleet yet.
  Instance& Add(std::unique_ptr<Instance> instance);
  // False when there is no such id.
  bool Remove(const std::string& id);

  size_t size() const { return order_.size(); }
  std::vector<std::string> Ids() const;
  // In spawn order.
  const std::vector<std::unique_ptr<Instance>>& instances() const { return order_; }

 private:
  std::vector<std::unique_ptr<Instance>> order_;
  std::unordered_map<std::string, Instance*> by_id_;
};

}  // namespace sleigh::server
