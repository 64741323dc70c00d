// Version, context lifetime and error reporting.
#include "api/firewall.hpp"

#include <cstring>

static_assert(static_cast<int>(dronecine::Status::Internal) == DC_ERROR_INTERNAL, "Status mirrors dc_status");
static_assert(static_cast<int>(dronecine::Status::Capacity) == DC_ERROR_CAPACITY, "Status mirrors dc_status");
static_assert(static_cast<int>(dronecine::Status::BadFormat) == DC_ERROR_BAD_FORMAT, "Status mirrors dc_status");

extern "C" {

DC_API int32_t dc_abi_version(void) { return DC_ABI_VERSION; }
DC_API const char* dc_version_string(void) { return "0.1.0"; }

DC_API const char* dc_status_name(int32_t s) {
  switch (s) {
    case DC_OK: return "DC_OK";
    case DC_ERROR_NULL_ARGUMENT: return "DC_ERROR_NULL_ARGUMENT";
    case DC_ERROR_INVALID_ARGUMENT: return "DC_ERROR_INVALID_ARGUMENT";
    case DC_ERROR_BAD_SETTINGS: return "DC_ERROR_BAD_SETTINGS";
    case DC_ERROR_UNKNOWN_ID: return "DC_ERROR_UNKNOWN_ID";
    case DC_ERROR_IO: return "DC_ERROR_IO";
    case DC_ERROR_BAD_SCENE: return "DC_ERROR_BAD_SCENE";
    case DC_ERROR_NO_SCENE: return "DC_ERROR_NO_SCENE";
    case DC_ERROR_CANCELLED: return "DC_ERROR_CANCELLED";
    case DC_ERROR_DEGENERATE: return "DC_ERROR_DEGENERATE";
    case DC_ERROR_NOT_READY: return "DC_ERROR_NOT_READY";
    case DC_ERROR_BAD_FORMAT: return "DC_ERROR_BAD_FORMAT";
    case DC_ERROR_CAPACITY: return "DC_ERROR_CAPACITY";
    case DC_ERROR_INTERNAL: return "DC_ERROR_INTERNAL";
    default: return "DC_STATUS_UNKNOWN";
  }
}

DC_API dc_status dc_context_create(dc_context** out) {
  if (!out) return DC_ERROR_NULL_ARGUMENT;
  *out = nullptr;
  try {
    *out = new dc_context();
    return DC_OK;
  } catch (...) {
    return DC_ERROR_INTERNAL;
  }
}

DC_API void dc_context_destroy(dc_context* ctx) {
  try {
    delete ctx;
  } catch (...) {
    // Destructors do not throw; nothing may leave the ABI even if one did.
  }
}

DC_API const char* dc_last_error(dc_context* ctx) {
  if (!ctx) return "dc_last_error: ctx is NULL";
  ctx->returned_message = std::move(ctx->first_message);
  ctx->first_message.clear();
  ctx->first_status = DC_OK;
  return ctx->returned_message.c_str();
}

DC_API dc_status dc_last_status(const dc_context* ctx) { return ctx ? ctx->first_status : DC_ERROR_NULL_ARGUMENT; }

}  // extern "C"
