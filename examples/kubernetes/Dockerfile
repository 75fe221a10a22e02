# The image of examples/kubernetes/sweep-job.yaml: the twirl binary built from this
# repository, on a slim Debian with a shell. Build from the repository's root (its .git
# gives the commit each results directory records; without it the commit is "unknown"):
#   docker build -f examples/kubernetes/Dockerfile -t registry.example.com/twirl:latest .
FROM rust:1.89-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release -p twirl-cli --bin twirl

FROM debian:bookworm-slim
COPY --from=build /src/target/release/twirl /usr/local/bin/twirl
ENTRYPOINT ["twirl"]
