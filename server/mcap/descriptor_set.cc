#include "server/mcap/descriptor_set.h"

#include <functional>
#include <set>

#include <google/protobuf/descriptor.pb.h>

namespace conav::mcap {

std::string descriptor_set(const google::protobuf::Descriptor* d) {
  google::protobuf::FileDescriptorSet set;
  std::set<std::string> seen;
  std::function<void(const google::protobuf::FileDescriptor*)> add =
      [&](const google::protobuf::FileDescriptor* f) {
        if (!seen.insert(f->name()).second) return;
        for (int i = 0; i < f->dependency_count(); ++i) add(f->dependency(i));
        f->CopyTo(set.add_file());
      };
  add(d->file());
  return set.SerializeAsString();
}

}  // namespace conav::mcap
