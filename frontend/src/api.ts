// REST calls; controls carry the tab's client id (the control lease). The bodies and replies are typed by
// `generated/rest.ts`, which the server writes from its routes (`make messages`).
import type { RestRoutes } from "./generated/rest";

export type * from "./generated/rest";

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

export type Method = keyof RestRoutes;
/** Every path the server has, of any method. */
type KnownPath = { [M in Method]: keyof RestRoutes[M] }[Method];
type Body<M extends Method, P extends keyof RestRoutes[M]> = RestRoutes[M][P] extends { body: infer B } ? B : never;
type Reply<M extends Method, P extends keyof RestRoutes[M]> = RestRoutes[M][P] extends { reply: infer R } ? R : never;

/** A route the server has: its body and its reply are the generated types. */
export function api<M extends Method, P extends keyof RestRoutes[M] & string>(
  method: M, path: P, ...body: Body<M, P> extends undefined ? [] : [Body<M, P>]
): Promise<Reply<M, P>>;
/** A path made at run time (`/api/strategies/${name}`): the caller names the reply's type (a literal path of
 * a route is refused here, so a wrong body for it fails to compile instead of falling through). */
export function api<T = unknown, P extends string = string>(
  method: string, path: P extends KnownPath ? never : P, body?: unknown
): Promise<T>;
export async function api(method: string, path: string, body?: unknown): Promise<unknown> {
  const headers: Record<string, string> = { "X-Client-Id": clientId };
  if (body !== undefined) headers["Content-Type"] = "application/json";
  const r = await fetch(path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  const text = await r.text();
  const data: unknown = text ? JSON.parse(text) : null;
  if (!r.ok) {
    const detail = (data as { detail?: unknown } | null)?.detail ?? data;
    throw new ApiError(r.status, detail);
  }
  return data;
}
