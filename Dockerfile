# Heapseg workbench: Node builds the frontend, then the Python runtime serves it (`heapseg serve`).
# docker build -t heapseg . && docker run -p 8000:8000 -e HEAPSEG_TOKEN=... heapseg

FROM node:20-bookworm-slim AS frontend
WORKDIR /src/frontend
COPY frontend/package.json frontend/package-lock.json ./
RUN npm ci --no-audit --no-fund
COPY frontend/ ./
RUN npm run build

FROM python:3.11-slim-bookworm AS runtime
RUN apt-get update \
    && apt-get install -y --no-install-recommends libegl1 libgl1 libgomp1 \
    && rm -rf /var/lib/apt/lists/*
ENV MUJOCO_GL=egl PYTHONUNBUFFERED=1
WORKDIR /app
COPY pyproject.toml README.md ./
COPY backend/ backend/
RUN pip install --no-cache-dir -e .
COPY scenes/ scenes/
COPY strategies/ strategies/
COPY --from=frontend /src/frontend/dist/ frontend/dist/
RUN useradd --create-home heapseg && chown -R heapseg /app/scenes /app/strategies
USER heapseg
EXPOSE 8000
# Binding beyond loopback needs a token: give HEAPSEG_TOKEN, or one is generated and printed.
CMD ["sh", "-c", "exec heapseg serve --host 0.0.0.0 --port 8000 --scene scenes/paper-heap.yaml --strategy strategies/strategy-1.yaml ${HEAPSEG_TOKEN:+--token \"$HEAPSEG_TOKEN\"}"]
