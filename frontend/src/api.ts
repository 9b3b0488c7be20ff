// REST calls; controls carry the tab's client id (the control lease).
export let clientId = "";
export function setClientId(id: string): void {
  clientId = id;
}

export class ApiError extends Error {
  constructor(public status: number, public detail: unknown) {
    super(describe(detail));
  }
}

/** A request validation error (FastAPI's list of {loc, msg}) as "field: message"; anything else as is. */
function describe(detail: unknown): string {
  if (typeof detail === "string") return detail;
  if (Array.isArray(detail)) {
    return detail.map((d: { loc?: unknown[]; msg?: string; input?: unknown }) => {
      const where = (d.loc ?? []).filter((x) => x !== "body").join(".");
      return `${where ? `${where}: ` : ""}${d.msg ?? "invalid"}${d.input !== undefined ? ` (got ${JSON.stringify(d.input)})` : ""}`;
    }).join("; ");
  }
  return JSON.stringify(detail);
}

export async function api<T = unknown>(method: string, path: string, body?: unknown): Promise<T> {
  const headers: Record<string, string> = { "X-Client-Id": clientId };
  if (body !== undefined) headers["Content-Type"] = "application/json";
  const r = await fetch(path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  const text = await r.text();
  const data: unknown = text ? JSON.parse(text) : null;
  if (!r.ok) {
    const detail = (data as { detail?: unknown } | null)?.detail ?? data;
    throw new ApiError(r.status, detail);
  }
  return data as T;
}
