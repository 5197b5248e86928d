#include "server/app/replica_header.h"

#include <unistd.h>

#include <string_view>

namespace conav::app {
namespace {

class ReplicaHeader final : public grpc::experimental::Interceptor {
 public:
  explicit ReplicaHeader(const std::string& name) : name_(name) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(
            grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->emplace("x-conav-replica", name_);
    }
    methods->Proceed();
  }

 private:
  const std::string& name_;
};

class ReplicaHeaderFactory final : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  explicit ReplicaHeaderFactory(std::string name) : name_(std::move(name)) {}
  grpc::experimental::Interceptor* CreateServerInterceptor(
      grpc::experimental::ServerRpcInfo* info) override {
    // These streams add the header themselves (service::open_stream): an interceptor on a
    // call runs on every message it sends or receives.
    const std::string_view method = info->method();
    if (method == "/conav.v1.CoNav/Pilot" || method == "/conav.v1.CoNav/Robot") return nullptr;
    return new ReplicaHeader(name_);
  }

 private:
  const std::string name_;  // Outlives every call: the server owns the factory.
};

}  // namespace

std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> replica_header(
    const std::string& name) {
  std::vector<std::unique_ptr<grpc::experimental::ServerInterceptorFactoryInterface>> v;
  v.push_back(std::make_unique<ReplicaHeaderFactory>(name));
  return v;
}

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof(name) - 1) != 0 || name[0] == '\0') return "conav-server";
  return name;
}

}  // namespace conav::app
